# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: rmp/velocity_limits, parent: robot:panda/panda.urdf, params: {scale: 0.5}}
- {id: rmp/velocity_limits, parent: robot:planar_3link/planar_3link.urdf, params: {margin: 0.5}}
