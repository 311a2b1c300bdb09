# expect: 6:30: .*no_such_psd.csv
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: table, table: no_such_psd.csv, duration: 9}
