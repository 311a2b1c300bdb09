# expect: psd_huge.csv:3:1: f_hz 1e\+308 is too large
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: table, table: records/psd_huge.csv, duration: 9}
