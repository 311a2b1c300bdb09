# expect: 6:16: unknown psd model 'kanai' \(kanai-tajimi, clough-penzien, white, table or record\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  psd: {model: kanai, S0: 1, duration: 9}
