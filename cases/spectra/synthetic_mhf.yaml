# MHF spectra under the synthetic Kanai-Tajimi motion mhf generates itself
# (docs/records.md): no downloaded data.
#   mhf spectrum cases/spectra/synthetic_mhf.yaml --plot
name: synthetic-mhf
units: {force: kN, length: cm, time: s}
excitation:
  synthetic: {model: kanai-tajimi, pga: 350.0, duration: 20.0, dt: 0.01, seed: 7}
spectrum:
  periods: {from: 0.1, to: 4.0, count: 30}
  damping: 0.05
  law: mhf
  alpha: [0, 0.15, 0.30]
  method: both
