structure: {mass: [1.0], stiffness: [[39.5]]}
excitation:
  psd: {model: table, table: psd.csv, duration: 9}
