# Variants whose configurations cannot be studied: found before any run, each at its line in this file.
study:
  seeds: [1]
  variants:
    - {method: ours, robot: free_flyer, config: ../../configs/inspection/free_flyer.yaml, set: ["simulation.duration=2", "tree.nonexistent.params.k=1"]}
    - {method: plain, robot: panda, config: ../../configs/examples/panda_reach.yaml}
