study:
  seeds: [3, 010, 1, 3]
  variants:
    - {method: ../escaped, robot: free_flyer, config: ../../configs/inspection/free_flyer.yaml}
    - {method: ours, robot: 'a,b', config: ../../configs/inspection/free_flyer.yaml}
    - {method: .hidden, robot: free_flyer, config: ../../configs/inspection}
