"""Renders the pressure of a sluice run at three times (the first, middle and last snapshot),
with the boundary drawn as lines coloured by its kind, into PNG files.

    pvpython reports/paraview/render_pressure.py OUT [--out DIR]

OUT is a `sluice run --out` folder (it holds snapshots.xmf). Writes DIR/pressure_<time>.png
(DIR defaults to OUT). Needs ParaView 5.10 or later (pvpython); tested by
reports/tests/test_snapshot_output.py where pvpython is installed.

Kinds (the "kind" field of particles and boundary segments): 0 fluid, 1 wall, 2 velocity
opening (inlet), 3 pressure opening (outlet)."""

import argparse
from pathlib import Path

from paraview.simple import (ColorBy, ExtractCellsByType, GetActiveViewOrCreate, GetAnimationScene,
                             GetColorTransferFunction, GetScalarBar, Render, ResetCamera,
                             SaveScreenshot, Show, Xdmf3ReaderS)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="the --out folder of a sluice run")
    parser.add_argument("--out", type=Path, default=None, help="where the PNG files go")
    args = parser.parse_args()
    out = args.out or args.run
    out.mkdir(parents=True, exist_ok=True)

    reader = Xdmf3ReaderS(FileName=[str(args.run / "snapshots.xmf")])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues) or [0.0]
    chosen = sorted({times[0], times[len(times) // 2], times[-1]})

    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1200, 600]
    # Each step holds the particles (poly-vertex cells) and the boundary (2-node polylines); they
    # are told apart by cell type, which does not depend on the reader's block names.
    # (ExtractBlock with data-assembly selectors crashed pvpython 5.11 on this reader's output.)
    particles = ExtractCellsByType(Input=reader, CellTypes=["Polyvertex", "Vertex"])
    boundary = ExtractCellsByType(Input=reader, CellTypes=["Polyline", "Line"])
    shown = Show(particles, view)
    shown.SetRepresentationType("Points")
    shown.PointSize = 4
    ColorBy(shown, ("POINTS", "pressure"))
    shown.SetScalarBarVisibility(view, True)
    GetScalarBar(GetColorTransferFunction("pressure"), view).Title = "pressure [Pa]"
    lines = Show(boundary, view)
    lines.SetRepresentationType("Wireframe")
    lines.LineWidth = 3
    ColorBy(lines, ("CELLS", "kind"))
    view.InteractionMode = "2D"
    ResetCamera(view)

    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    for t in chosen:
        scene.AnimationTime = t
        shown.RescaleTransferFunctionToDataRange(False, True)
        Render(view)
        SaveScreenshot(str(out / f"pressure_{t:.6g}.png"), view, ImageResolution=[1200, 600])
        print(out / f"pressure_{t:.6g}.png")


if __name__ == "__main__":
    main()
