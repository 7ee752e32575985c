// OpenSCAD modules, for loops, named colours, minkowski rounding (read as an offset), and the
// % (background: not geometry) and # (highlight: geometry) modifiers.
// Equivalent qtrace scene: rounded.json. Regenerate the .csg: openscad -o rounded.csg rounded.scad
$fn = 32;

module rounded_box(size, r) {
  minkowski() {
    cube([size[0] - 2 * r, size[1] - 2 * r, size[2] - 2 * r], center = true);
    sphere(r);
  }
}

color("SteelBlue") rounded_box([3, 2, 1], 0.25);
for (i = [0:3]) translate([i * 1.2 - 1.8, 2.5, 0]) color([i / 3, 0.5, 1 - i / 3]) sphere(0.4 + 0.05 * i);
%cube(10);
translate([0, -2.5, 0]) #difference() {
  cube([2, 1, 1], center = true);
  rotate([90, 0, 0]) cylinder(h = 2, r = 0.3, center = true);
}
