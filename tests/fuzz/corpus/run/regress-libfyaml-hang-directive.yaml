ucture:
%  mass: [0.0, 1.0], [-100, 100]]# expect: neither an 'excitation' nor am, time: ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿs}
structure:
  mass: [0.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]

