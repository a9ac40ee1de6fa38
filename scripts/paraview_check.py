#!/usr/bin/env pvpython
"""Opens a spinflex XDMF result with ParaView (pvpython) and prints its blocks, cell counts,
arrays and the sum of the cell volumes. usage: pvpython scripts/paraview_check.py RESULT.xdmf
"""
import sys
from paraview.simple import XDMFReader, UpdatePipeline, servermanager
r = XDMFReader(FileNames=[sys.argv[1]])
UpdatePipeline()
data = servermanager.Fetch(r)
print(data.GetClassName(), data.GetNumberOfBlocks() if hasattr(data, "GetNumberOfBlocks") else "")
for i in range(data.GetNumberOfBlocks()):
    b = data.GetBlock(i)
    print("block", i, b.GetClassName(), "cells", b.GetNumberOfCells(), "points", b.GetNumberOfPoints(),
          "arrays", [b.GetCellData().GetArrayName(k) for k in range(b.GetCellData().GetNumberOfArrays())])
    vol = b.GetCellData().GetArray("volume")
    if vol:
        s = sum(vol.GetValue(k) for k in range(vol.GetNumberOfTuples()))
        print("  sum volume", s)
