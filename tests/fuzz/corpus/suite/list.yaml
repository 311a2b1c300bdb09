name: fz
case: c.yaml
records:
  - {name: elcentro, record: elcentro.txt, format: single, dt: 0.02, scale: 100}
  - {name: kt-01, synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 1}}
intensities: [0.5, 1.0, 1.5]
duration: 40.0
baseline: uncontrolled
criteria:
  storey_heights: [400, 400]
  gravity: 981.0
