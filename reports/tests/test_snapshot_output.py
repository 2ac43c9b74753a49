"""What users see of a run (issue 18, items 1 and 2): the XDMF index opens with ParaView's reader
where pvpython is installed, and otherwise every DataItem it names exists in its HDF5 file with the
declared dimensions and number type; each field carries its SI unit (HDF5 attribute and XDMF
Information); particles have persistent ids and kind codes that tell fluid, wall, velocity-opening
and pressure-opening vertices apart; the boundary is its own grid of segments; `sluice run
--dry-run` writes the initial state and stops; `sluice keys` lists every scene key."""

import json
import os
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SLUICE = ROOT / "build" / "solver" / "sluice"
OPEN_CHANNEL = ROOT / "verification" / "poiseuille_open" / "channel.toml"
RENDER_SCRIPT = ROOT / "reports" / "paraview" / "render_pressure.py"

pytestmark = pytest.mark.skipif(not SLUICE.is_file(), reason="build/solver/sluice not built")

KIND_CODES = {0: "fluid", 1: "wall vertex", 2: "velocity-opening vertex", 3: "pressure-opening vertex"}


def sluice(*args, timeout=300):
    proc = subprocess.run([str(SLUICE), *map(str, args)], capture_output=True, text=True, timeout=timeout)
    assert proc.returncode >= 0, proc.stderr
    return proc


@pytest.fixture(scope="module")
def open_run(tmp_path_factory):
    """The open Poiseuille channel, coarse and short: openings create and remove particles."""
    out = tmp_path_factory.mktemp("open_run")
    proc = sluice("run", OPEN_CHANNEL, "--out", out, "--set", "numerics.dr=0.1", "--set", "time.end=1.5",
                  "--set", "output.interval=0.5", "--set", "output.probe_every_step=false",
                  "--set", 'output.fields=["velocity", "pressure", "kind", "volume"]')
    assert proc.returncode == 0, proc.stderr
    return out


def data_items(xmf: Path):
    """(grid name, DataItem element) for every DataItem of the index."""
    root = ET.parse(xmf).getroot()
    for grid in root.iter("Grid"):
        for child in grid:
            for item in child.iter("DataItem"):
                yield grid.get("Name"), child, item


def test_every_data_item_exists_with_its_declared_shape_and_type(open_run):
    h5py = pytest.importorskip("h5py")
    xmf = open_run / "snapshots.xmf"
    n_items = 0
    for _, _, item in data_items(xmf):
        file, path = item.text.strip().split(":")
        dims = tuple(int(d) for d in item.get("Dimensions").split())
        with h5py.File(open_run / file, "r") as f:
            assert path in f, f"{file}:{path} named by the index is missing"
            data = f[path]
            assert data.shape == dims, f"{file}:{path}"
            kind = "Int" if data.dtype.kind == "i" else "Float"
            assert item.get("NumberType") == kind and int(item.get("Precision")) == data.dtype.itemsize
        n_items += 1
    assert n_items > 10


def test_each_field_carries_its_unit_in_hdf5_and_in_the_index(open_run):
    h5py = pytest.importorskip("h5py")
    expected = {"position": "m", "velocity": "m/s", "pressure": "Pa", "volume": "m^2", "kind": "1", "id": "1"}
    root = ET.parse(open_run / "snapshots.xmf").getroot()
    for grid in root.iter("Grid"):
        if grid.get("Name") != "particles":
            continue
        for attribute in grid.findall("Attribute"):
            info = attribute.find("Information")
            assert info is not None and info.get("Name") == "units", attribute.get("Name")
            assert info.get("Value") == expected[attribute.get("Name")]
    first = sorted((open_run / "snapshots").glob("snap_*.h5"))[0]
    with h5py.File(first, "r") as f:
        for name, unit in expected.items():
            assert f[name].attrs["units"].decode() == unit, name


def test_ids_persist_and_kinds_separate_fluid_walls_and_openings(open_run):
    h5py = pytest.importorskip("h5py")
    import numpy as np

    files = sorted((open_run / "snapshots").glob("snap_*.h5"))
    assert len(files) == 4
    ids = []
    for path in files:
        with h5py.File(path, "r") as f:
            i, k = f["id"][:], f["kind"][:]
            assert len(np.unique(i)) == len(i)
            assert set(np.unique(k)) == set(KIND_CODES)
            ids.append(dict(zip(i.tolist(), k.tolist())))
    # vertices keep their ids; particles released later take ids above every earlier one
    vertices = {i for i, k in ids[0].items() if k != 0}
    assert all(i in ids[-1] and ids[-1][i] == ids[0][i] for i in vertices)
    new = set(ids[-1]) - set(ids[0])
    assert new and min(new) > max(ids[0])
    with h5py.File(open_run / "snapshots" / "boundary.h5", "r") as f:
        assert set(np.unique(f["kind"][:])) == {1, 2, 3}
        assert f["segments"].shape[1] == 2


def test_every_step_holds_the_particles_and_the_boundary_as_a_polyline_grid(open_run):
    # ParaView 5.11's XDMF3 readers read only the first grid of a domain: the boundary is in each
    # step's spatial collection, not beside the time series
    root = ET.parse(open_run / "snapshots.xmf").getroot()
    domain = root.find("Domain")
    (temporal,) = domain.findall("Grid")
    assert temporal.get("CollectionType") == "Temporal"
    steps = temporal.findall("Grid")
    assert len(steps) == 4
    for step in steps:
        assert step.get("CollectionType") == "Spatial" and step.find("Time") is not None
        names = [g.get("Name") for g in step.findall("Grid")]
        assert names == ["particles", "boundary"]
        topology = step.findall("Grid")[1].find("Topology")
        assert topology.get("TopologyType") == "Polyline" and topology.get("NodesPerElement") == "2"


def paraview_command():
    """pvpython, under xvfb-run when there is no display (rendering needs an X server); None
    where that is not possible."""
    if shutil.which("pvpython") is None:
        return None
    if os.environ.get("DISPLAY"):
        return ["pvpython"]
    if shutil.which("xvfb-run") is None:
        return None
    return ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "pvpython"]


@pytest.mark.skipif(paraview_command() is None,
                    reason="ParaView (pvpython) not installed, or no display and no xvfb-run")
def test_paraview_opens_the_run_and_renders_pressure_at_three_times(open_run, tmp_path):
    command = paraview_command() + [str(RENDER_SCRIPT), str(open_run), "--out", str(tmp_path)]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if proc.returncode != 0 and "bad X server connection" in proc.stderr:
        # xvfb-run -a can hand out a display whose server is not up yet: one retry
        proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-4000:]
    assert len(list(tmp_path.glob("pressure_*.png"))) == 3


def test_dry_run_writes_the_initial_snapshot_and_the_boundary_and_stops(tmp_path):
    out = tmp_path / "dry"
    proc = sluice("run", OPEN_CHANNEL, "--out", out, "--dry-run")
    assert proc.returncode == 0, proc.stderr
    assert "estimate:" in proc.stdout
    assert (out / "resource_estimate.txt").read_text().startswith("estimate:")
    assert [p.name for p in sorted((out / "snapshots").glob("*.h5"))] == ["boundary.h5", "snap_00000000.h5"]
    assert not (out / "checkpoint.h5").exists() and not (out / "diagnostics.csv").exists()
    assert json.loads((out / "summary.json").read_text())["status"] == "dry_run"


def test_dry_run_with_restart_or_bad_input_is_refused_with_status_2(tmp_path):
    out = tmp_path / "dry"
    proc = sluice("run", OPEN_CHANNEL, "--out", out, "--dry-run", "--restart")
    assert proc.returncode == 2
    proc = sluice("run", OPEN_CHANNEL, "--out", out, "--dry-run", "--set", "numerics.dr=-1")
    assert proc.returncode == 2
    assert "channel.toml" in proc.stderr and "numerics.dr" in proc.stderr and "-1" in proc.stderr
    assert not (out / "snapshots" / "snap_00000000.h5").exists()


def test_keys_lists_every_key_with_type_default_range_unit_and_meaning():
    proc = sluice("keys", "--format", "json")
    assert proc.returncode == 0, proc.stderr
    keys = json.loads(proc.stdout)
    assert {"numerics.dr", "boundary[].kind", "pressure.tolerance", "probe[].n_points"} <= {k["key"] for k in keys}
    for k in keys:
        assert set(k) == {"key", "type", "default", "range", "unit", "meaning"}
        assert k["type"] and k["default"] and k["meaning"], k
    markdown = sluice("keys").stdout
    assert markdown in (ROOT / "README.md").read_text(encoding="utf-8")
    assert sluice("keys", "--format", "xml").returncode == 2


def test_diagnostics_units_name_every_column_in_order(open_run):
    header = (open_run / "diagnostics.csv").read_text().splitlines()[0].split(",")
    units = json.loads((open_run / "diagnostics_units.json").read_text())
    assert list(units) == header
    assert units["time"] == "s" and units["max_speed"] == "m/s" and units["kinetic_energy"] == "J/m"
