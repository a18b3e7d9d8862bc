# The thesis cyclic test (Lalwani 2017, Sec. 5.3.3) in Tcl OpenSees with the lead-rubber
# element (docs/opensees.md, "Tcl OpenSees"). Units kN, mm, s.
#
#   LD_LIBRARY_PATH=<dir of LeadRubber.so> OpenSees thesis-cyclic.tcl [P [amplitude [out]]]
#
# The bearing stands on node 1 (bottom plate, fixed) with node 2 (top plate) at its height,
# the top rotation fixed. The axial load P (default 178 kN) is a nodal load at node 2 in 10
# load-control steps, then held; the top plate goes through two cycles 0 -> +A -> -A -> 0
# (A default 150 mm) by displacement control in 1 mm steps. After every step the script
# writes "u w F P" (the element's lateral deformation, shortening, lateral force and axial
# force in its own basic system) to `out` (default thesis-cyclic.out).

set P [expr {$argc > 0 ? [lindex $argv 0] : 178.0}]
set A [expr {$argc > 1 ? [lindex $argv 1] : 150.0}]
set out [expr {$argc > 2 ? [lindex $argv 2] : "thesis-cyclic.out"}]
set H 117.0  ;# 20 x 3 mm rubber + 19 x 3 mm shims

wipe
model basic -ndm 2 -ndf 3
node 1 0.0 0.0
node 2 0.0 $H
fix 1 1 1 1
fix 2 0 0 1
# The element from its preset; the parameters could also be -file thesis-lrb.toml or the
# 18 flat values; -orient, -shearDist, -mass, -doRayleigh as the built-in bearings.
element LeadRubber 1 1 2 -preset thesis-lrb -shearDist 0.5

system FullGeneral
numberer Plain
constraints Plain
test NormDispIncr 1.0e-12 50 0
algorithm Newton

# the axial load
timeSeries Linear 1
pattern Plain 1 1 { load 2 0.0 [expr {-$P}] 0.0 }
integrator LoadControl 0.1
analysis Static
if {[analyze 10] != 0} { error "the axial load $P kN did not converge" }
loadConst -time 0.0

# the lateral cycles: a unit reference load in x, displacement control of node 2, dof 1
timeSeries Linear 2
pattern Plain 2 2 { load 2 1.0 0.0 0.0 }
set fh [open $out w]
set current 0.0
set du_prev 0.0
proc leg {from to} {
    set n [expr {max(1, round(abs($to - $from)))}]
    set targets {}
    for {set i 1} {$i <= $n} {incr i} { lappend targets [expr {$from + ($to - $from) * $i / double($n)}] }
    return $targets
}
set path {}
for {set cycle 0} {$cycle < 2} {incr cycle} {
    set path [concat $path [leg 0.0 $A] [leg $A [expr {-$A}]] [leg [expr {-$A}] 0.0]]
}
foreach target $path {
    set du [expr {$target - $current}]
    if {$du != $du_prev} {
        integrator DisplacementControl 2 1 $du
        analysis Static
        set du_prev $du
    }
    if {[analyze 1] != 0} { error "step to u = $target mm did not converge" }
    set current $target
    set bd [eleResponse 1 basicDeformation]
    set bf [eleResponse 1 basicForce]
    puts $fh [format "%.17g %.17g %.17g %.17g" [lindex $bd 1] [expr {-[lindex $bd 0]}] \
        [lindex $bf 1] [expr {-[lindex $bf 0]}]]
}
close $fh
puts "thesis cyclic test: P = $P kN, +/-$A mm, [llength $path] steps written to $out"
