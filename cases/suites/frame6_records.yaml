# Case III of the six-storey frame (cases/frame6/case3.yaml, MODEL.md 6.2) on the
# real records of ../shared/data/records (SOURCES.md there), at two intensities.
# The records are found through --records, MHF_RECORDS or this folder:
#   mhf suite cases/suites/frame6_records.yaml --records ../shared/data/records
# Scale factors: file units to cm/s^2 (the case's units), then each record
# normalised to a PGA of about 0.35 g (343 cm/s^2) so that the intensities
# mean the same for every record:
#   El Centro S00E (Caltech, m/s^2, PGA 3.417 m/s^2): 100 * 343/341.7 = 100.4
#   El Centro 180 (PEER, g, 0.31288 g):  980.665 * 0.35/0.31288 = 1097
#   Northridge Arleta 360 (g, 0.30806 g):  980.665 * 0.35/0.30806 = 1114
#   Loma Prieta Corralitos 000 (g, 0.64473 g):  980.665 * 0.35/0.64473 = 532.4
#   San Fernando Pacoima Dam 164 (g, 1.21904 g):  980.665 * 0.35/1.21904 = 281.6
name: frame6-records
case: ../frame6/case3.yaml
records:
  - {name: elcentro-s00e, record: elcentro_1940_s00e_caltech_m_s2.txt, format: single, dt: 0.02, scale: 100.4}
  - {name: elcentro-180, record: I-ELC180.AT2, scale: 1097}
  - {name: northridge-arl360, record: ARL360.at2, scale: 1114}
  - {name: lomaprieta-cls000, record: RSN753_LOMAP_CLS000.AT2, scale: 532.4}
  - {name: sanfernando-pul164, record: RSN77_SFERN_PUL164.AT2, scale: 281.6}
intensities: [0.5, 1.0]
baseline: uncontrolled
criteria:
  storey_heights: [400, 400, 400, 400, 400, 400]
  gravity: 981.0
