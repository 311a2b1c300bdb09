# frame6_case1.tcl - the bare six-storey frame of cases/frame6/case1.yaml
# (MODEL.md 6.2, Case I: the dampers have g = 0, so they carry no force) as
# an OpenSees model, for `mhf compare` (docs/compare.md).
#
#   OpenSees frame6_case1.tcl /path/to/elcentro_1940_s00e_caltech_m_s2.txt
#   mhf run cases/frame6/case1.yaml --records ../shared/data/records -o out/case1
#   mhf compare out/case1 frame6_case1_disp.out --scale 1 --source linear
#
# Units: kN, cm, s (as the case). One node per floor, one DOF each (the
# floor's horizontal displacement relative to the ground), all at x = 0.
#
# The stiffness is the case's full (condensed, coupled) 6 x 6 matrix K, not
# a shear building's, so it is built exactly as a network of linear
# springs (zeroLength elements with Elastic materials):
#   between floors i and j (i < j): stiffness -K(i,j)
#   between floor i and the ground:  the row sum  K(i,1) + ... + K(i,6)
# whose assembled stiffness is K term by term (the springs for positive
# off-diagonal terms have negative stiffness: only their sum is physical).
#
# Damping: classical, 0.5 % in every mode, as the case's `damping: {modal:
# 0.005}` (modalDamping, OpenSees 3.3 and later; on older versions the
# Rayleigh line below, exact at modes 1 and 3 only).
#
# Excitation: the El Centro S00E Caltech record, one value per line in
# m/s^2 at dt = 0.02 s, times 100 for cm/s^2; linear between samples (a
# Path time series interpolates linearly, as mhf does).
#
# Recorders (with -time, so the first column is the time):
#   frame6_case1_disp.out   relative displacements of floors 1-6 (mhf's y1..y6)
#   frame6_case1_accel.out  absolute accelerations (-timeSeries adds the ground's; a1..a6)

wipe
set record [expr {$argc > 0 ? [lindex $argv 0] : "elcentro_1940_s00e_caltech_m_s2.txt"}]
set dt 0.02
set scale 100.0

model BasicBuilder -ndm 1 -ndf 1

# floor masses, kN s^2 / cm (structure.mass)
set m {2.527 2.527 2.527 2.527 2.527 2.527}
# stiffness, kN/cm (structure.stiffness), rows 1..6
set K {
  {  3223   -2334   307.8   -31.6       3     1.7 }
  { -2334    3655   -1777   262.8   -25.4     2.7 }
  { 307.8   -1777    2892   -1605   222.6   -20.9 }
  { -31.6   262.8   -1605    2454   -1263   179.8 }
  {     3   -25.4   222.6   -1263    2045  -981.8 }
  {   1.7     2.7   -20.9   179.8  -981.8   817.8 }
}
set n 6

# node 100: the ground (fixed); nodes 1..6: the floors
node 100 0.0
fix 100 1
for {set i 1} {$i <= $n} {incr i} {
  node $i 0.0 -mass [lindex $m [expr {$i - 1}]]
}

# the spring network of K
set tag 0
for {set i 1} {$i <= $n} {incr i} {
  set row [lindex $K [expr {$i - 1}]]
  set sum 0.0
  foreach k $row { set sum [expr {$sum + $k}] }
  incr tag
  uniaxialMaterial Elastic $tag $sum
  element zeroLength $tag 100 $i -mat $tag -dir 1
  for {set j [expr {$i + 1}]} {$j <= $n} {incr j} {
    set kij [lindex $row [expr {$j - 1}]]
    if {$kij == 0} { continue }
    incr tag
    uniaxialMaterial Elastic $tag [expr {-$kij}]
    element zeroLength $tag $i $j -mat $tag -dir 1
  }
}

# the ground motion along the floors' DOF (influence vector r = 1)
timeSeries Path 1 -dt $dt -filePath $record -factor $scale
pattern UniformExcitation 1 1 -accel 1

# classical damping, 0.5 % in every mode
set lambda [eigen -fullGenLapack $n]
modalDamping 0.005
# older OpenSees: Rayleigh damping through modes 1 and 3 instead
#   set w1 [expr {sqrt([lindex $lambda 0])}]; set w3 [expr {sqrt([lindex $lambda 2])}]
#   set a0 [expr {2 * 0.005 * $w1 * $w3 / ($w1 + $w3)}]; set a1 [expr {2 * 0.005 / ($w1 + $w3)}]
#   rayleigh $a0 0.0 0.0 $a1
puts "periods (s): [lmap l $lambda {expr {2 * acos(-1) / sqrt($l)}}]"

recorder Node -file frame6_case1_disp.out -time -node 1 2 3 4 5 6 -dof 1 disp
recorder Node -file frame6_case1_accel.out -time -timeSeries 1 -node 1 2 3 4 5 6 -dof 1 accel

# linear transient analysis: average acceleration (Newmark 1/2, 1/4) at a
# tenth of the record step, for the record's 53.76 s and 10 s after
constraints Plain
numberer Plain
system FullGeneral
test NormDispIncr 1e-12 10
algorithm Linear
integrator Newmark 0.5 0.25
analysis Transient
set h [expr {$dt / 10.0}]
set steps [expr {int(round(63.76 / $h))}]
set ok [analyze $steps $h]
puts "analysis: [expr {$ok == 0 ? "done" : "failed"}], $steps steps of $h s"
wipe
