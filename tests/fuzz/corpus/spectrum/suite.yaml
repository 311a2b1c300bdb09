excitation:
  suite: x.yaml
spectrum: {periods: {from: 0.1, to: 1, count: 3}, alpha: [0]}
