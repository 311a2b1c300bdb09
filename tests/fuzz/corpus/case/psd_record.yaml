structure: {mass: [1.0], stiffness: [[39.5]]}
excitation:
  psd: {model: record, record: {record: a.txt, format: single, dt: 0.01, scale: 2}}
