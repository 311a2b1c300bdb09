# Case III of the six-storey frame (cases/frame6/case3.yaml, MODEL.md 6.2) under
# 20 Kanai-Tajimi motions (seeds 1-20: PGA 300 cm/s^2, 30 s at 0.01 s), with the
# uncontrolled frame as baseline: no downloaded data needed.
#   mhf suite cases/suites/frame6_synthetic.yaml
# Storey heights (400 cm, the drifts of J1/J4) are an assumption: MODEL.md gives
# no geometry beyond the brace cosines. gravity: g in cm/s^2 (the case's units).
name: frame6-synthetic
case: ../frame6/case3.yaml
records:
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 1}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 2}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 3}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 4}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 5}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 6}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 7}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 8}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 9}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 10}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 11}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 12}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 13}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 14}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 15}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 16}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 17}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 18}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 19}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 30, dt: 0.01, seed: 20}}
baseline: uncontrolled
criteria:
  storey_heights: [400, 400, 400, 400, 400, 400]
  gravity: 981.0
