// OpenSCAD transforms, all exported as multmatrix: Euler rotation, axis-angle rotation,
// non-uniform and uniform scale, mirror, an explicit shear matrix.
// Equivalent qtrace scene: transforms.json. Regenerate the .csg: openscad -o transforms.csg transforms.scad
$fn = 48;

rotate([30, 0, 45]) cube([2, 1, 0.5], center = true);
translate([4, 0, 0]) rotate(a = 30, v = [1, 1, 0]) cylinder(h = 2, r = 0.5, center = true);
translate([0, 4, 0]) scale([1, 2, 0.5]) sphere(1);
translate([4, 4, 0]) mirror([1, 0, 0]) translate([1, 0, 0]) cylinder(h = 1.5, r1 = 0.8, r2 = 0.3);
multmatrix([[1, 0.5, 0, 0], [0, 1, 0, -4], [0, 0, 1, 0], [0, 0, 0, 1]]) cube(1);
translate([4, -4, 0]) scale(0.5) rotate([0, 90, 0]) cylinder(h = 3, r = 1, center = true);
