# >= 0
units: {force: kN, length: cm,''''''''''''''''''''''''''////////////md:mo`de d2,)law:ion: 2, dt: 0.01=

