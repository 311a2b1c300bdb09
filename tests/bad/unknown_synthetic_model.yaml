# expect: unknown synthetic model 'kanai-tajima' \(did you mean 'kanai-tajimi'\?\)
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {model: kanai-tajima}
