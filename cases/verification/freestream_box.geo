// Unit box of tetrahedra for freestream-preservation (geometric conservation law)
// tests. One marker: farfield.
SetFactory("OpenCASCADE");
Mesh.MshFileVersion = 4.1;
If (!Exists(level)) level = 1; EndIf
Mesh.CharacteristicLengthMin = 0.2 / level;
Mesh.CharacteristicLengthMax = 0.2 / level;
Box(1) = {0, 0, 0, 1, 1, 1};
Physical Volume("fluid") = {1};
Physical Surface("farfield") = {1:6};
