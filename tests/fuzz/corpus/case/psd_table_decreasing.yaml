# expect: psd_decreasing.csv:4:1: f_hz must increase: 1 follows 2
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: table, table: records/psd_decreasing.csv, duration: 9}
