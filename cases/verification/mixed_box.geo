// Box [0,3] x [0,1] x [0,1] with all four cell types, for the mesh tests:
//   x in [0,1] hexahedra (structured extrusion of a quadrangle face),
//   x in [1,2] tetrahedra, with pyramids where they meet the hexahedra's quadrangles,
//   x in [2,3] prisms (structured extrusion of a triangle face).
// Markers: xmin, xmax, sides. Volume 3 m^3 exactly.
Mesh.MshFileVersion = 4.1;
lc = 0.34;
Point(1) = {1, 0, 0, lc};
Point(2) = {1, 1, 0, lc};
Point(3) = {1, 1, 1, lc};
Point(4) = {1, 0, 1, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 2, 3, 4} = 4;
Transfinite Surface{1};
Recombine Surface{1};
hex[] = Extrude {-1, 0, 0} { Surface{1}; Layers{3}; Recombine; };
tet[] = Extrude {1, 0, 0} { Surface{1}; };
prism[] = Extrude {1, 0, 0} { Surface{tet[0]}; Layers{3}; Recombine; };
Physical Volume("fluid") = {hex[1], tet[1], prism[1]};
Physical Surface("xmin") = {hex[0]};
Physical Surface("xmax") = {prism[0]};
Physical Surface("sides") = {hex[{2:5}], tet[{2:5}], prism[{2:5}]};
