// A small CAD part: an L-bracket with two diagonal struts, three holes in the base and two in the
// wall (modules and for loops, as real models use them).
// Equivalent qtrace scene: bracket.json. Regenerate the .csg: openscad -o bracket.csg bracket.scad
$fn = 64;
t = 0.4;

module hole(h) cylinder(h = h, r = 0.2);

difference() {
  union() {
    cube([4, 2, t]);
    cube([4, t, 2]);
    for (x = [0.3, 3.4]) intersection() {
      translate([x, t, t]) rotate([45, 0, 0]) translate([0, -0.15, -1]) cube([0.3, 0.3, 2]);
      cube([4, 2, 2]);
    }
  }
  for (x = [0.8, 2, 3.2]) translate([x, 1.3, -0.1]) hole(0.6);
  for (x = [0.8, 3.2]) translate([x, -0.1, 1.3]) rotate([-90, 0, 0]) hole(0.6);
}
