# Response spectra of the paper's SDOF family (MODEL.md 6.1) generalised
# over period: unit mass, 5 % inherent damping, one MHF damper with
# alpha = mu g / (m omega^2) in {0, 0.05, 0.15, 0.30, 0.40, 0.50}, under the
# 1940 El Centro S00E record (../shared/data/records/SOURCES.md section 4):
#   mhf spectrum cases/spectra/elcentro_mhf.yaml --records ../shared/data/records --plot
name: elcentro-mhf
units: {force: kN, length: cm, time: s}
excitation:
  ground:
    record: elcentro_1940_s00e_caltech_m_s2.txt   # found through --records or MHF_RECORDS
    format: single
    dt: 0.02
    scale: 100.0                                  # m/s^2 -> cm/s^2
spectrum:
  periods: {from: 0.05, to: 5.0, count: 100}      # log-spaced, s
  damping: 0.05
  law: mhf
  alpha: [0, 0.05, 0.15, 0.30, 0.40, 0.50]
  method: both
  duration: record                                # the record plus 5 periods
