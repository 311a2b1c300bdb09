# expect: 7:1: duration / step = 1.59e\+61 steps is more than the 1e\+10 supported \(step 6.28e-62 s: the highest natural frequency is 1e\+60 rad/s\)
# method: nonlinear
structure:
  mass: [1.0]
  stiffness: [[1e120]]
initial: {displacement: [1.0]}
analysis: {duration: 1, output_dt: 0.01}
