// OpenSCAD primitives and booleans: cubes (corner-based and centred), spheres by r and d,
// cylinders, cones and frusta, difference / union / intersection, colour and render().
// Equivalent qtrace scene: primitives.json. Regenerate the .csg: openscad -o primitives.csg primitives.scad
$fn = 48;

difference() {
  union() {
    cube([2, 3, 1]);
    translate([4, 0, 0]) cube(1.5, center = true);
    translate([0, 5, 0]) sphere(r = 1.2);
    translate([3, 5, 0]) sphere(d = 1.6);
  }
  translate([1, 1.5, -1]) cylinder(h = 3, r = 0.4);
  translate([4, 0, 0]) cylinder(h = 2, r1 = 0.6, r2 = 0.2, center = true);
}
translate([7, 0, 0]) color("red") cylinder(h = 2, r1 = 1, r2 = 0);
translate([7, 4, 0]) color([0.2, 0.4, 0.9]) intersection() {
  cube(2, center = true);
  sphere(1.3);
}
translate([0, -3, 0]) render() difference() {
  cylinder(h = 1, r = 1.5, center = true);
  cylinder(h = 2, r = 1, center = true);
}
