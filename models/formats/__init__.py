"""Reading and writing part files and layouts: JSON, CSV, DXF, SVG, STL, GDSII and OASIS (one
table, ``part_files.FORMATS``), the selectors that pick one part of a file with several, the
flattening of drawn curves, and writing a part as a GDS cell."""
