//Maya ASCII 2024 scene
//Name: prop.ma
//Last modified: Sat, Dec 12, 2026 09:00:00 AM
//Codeset: UTF-8
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode transform -n "crate";
	setAttr ".t" -type "double3" 0 0.5 0 ;
createNode mesh -n "crateShape" -p "crate";
	setAttr -k off ".v";
	setAttr ".uvst[0].uvsn" -type "string" "map1";
	setAttr -s 8 ".vt[0:7]"  -0.5 -0.5 0.5 0.5 -0.5 0.5 -0.5 0.5 0.5 0.5 0.5 0.5
		 -0.5 0.5 -0.5 0.5 0.5 -0.5 -0.5 -0.5 -0.5 0.5 -0.5 -0.5;
	setAttr -s 12 ".ed[0:11]"  0 1 0 2 3 0 4 5 0 6 7 0 0 2 0 1 3 0 2 4 0
		 3 5 0 4 6 0 5 7 0 6 0 0 7 1 0;
	setAttr -s 6 -ch 24 ".fc[0:5]" -type "polyFaces" 
		f 4 0 4 -2 -4
		f 4 1 5 -3 -5
		f 4 2 6 -4 -6
		f 4 3 7 -1 -7
		f 4 -12 -10 -8 -6
		f 4 10 4 6 8 ;
// End of prop.ma
