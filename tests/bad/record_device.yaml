# expect: /dev/zero.*not a regular file
# limit-mb: 400
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  ground: {record: /dev/zero, dt: 0.01}
