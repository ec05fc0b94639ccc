"""A network and its result files -> OVITO (GSD) or ParaView (.vtu + .pvd)
(``python -m analysis export``): the frames every given file has, each as per-particle
and per-contact arrays (:func:`frame_record`)."""

from pathlib import Path

from analysis.io.backbone_file import read_backbone
from analysis.io.checks import OptionError
from analysis.io.export import write_gsd, write_vtk
from analysis.io.force_file import read_forces
from analysis.io.frame_analysis import select_frames
from analysis.io.network import NetworkFormatError, read_network, read_strains
from analysis.io.paths import check_inputs, check_outputs
from analysis.io.rigidity_file import read_rigidity
from analysis.observables.force_network import frame_record

READERS = {"forces": read_forces, "backbone": read_backbone, "rigidity": read_rigidity}


def export_network(network, output, fmt, frames="all", solution=0, forces=None, backbone=None, rigidity=None):
    """Write the export; returns the names of the result kinds given and the number of
    frames written.  ``frames`` 'all': the frames every given file has; any other
    selection must be in every file."""
    given = {k: v for k, v in (("forces", forces), ("backbone", backbone), ("rigidity", rigidity)) if v}
    check_inputs(network, *given.values())
    out = Path(output)
    if fmt == "vtk" and out.exists() and not out.is_dir():
        raise OptionError("-o", str(out), "a directory (--format vtk writes one .vtu per frame and kind)")
    if fmt == "ovito":
        check_outputs([out], [network, *given.values()])
    results = {kind: {f.network_frame: f for f in READERS[kind](path).frames} for kind, path in given.items()}
    _, _, strains = read_strains(network)
    indices = select_frames(frames, len(strains), network)
    for kind, by_frame in results.items():       # each exported frame must be in every result file
        missing = [k for k in indices if k not in by_frame]
        if missing and frames == "all":
            indices = [k for k in indices if k in by_frame]
        elif missing:
            raise NetworkFormatError(f"{given[kind]}: has no frame for network frame {missing[0]} "
                                     f"(it has {sorted(by_frame)[:8]}...)")
    if not indices:
        raise NetworkFormatError(f"{network}: no frame is in every result file given")
    if fmt == "vtk":     # every file it will write, checked against the inputs first
        check_outputs([out / f"{kind}_{k}.vtu" for kind in ("particles", "contacts") for k in range(len(indices))]
                      + [out / "particles.pvd", out / "contacts.pvd"], [network, *given.values()])
    if "forces" in results:
        check_solution(solution, given["forces"], [results["forces"][k] for k in indices])
    net = read_network(network, frames=indices)
    records = [frame_record(frame, *(results[kind][k] if kind in results else None
                                     for kind in ("forces", "backbone", "rigidity")),
                            solution=solution, where=(given, k))
               for k, frame in zip(indices, net.frames)]
    (write_gsd if fmt == "ovito" else write_vtk)(out, records)
    return list(given), len(records)


def check_solution(solution, path, frames):
    """``solution`` K exists in every frame of a force file that stores solutions."""
    for f in frames:
        stored = len(f.normal)
        if stored and solution >= stored:
            raise OptionError("--solution", solution, f"a stored solution, 0..{stored - 1}",
                              f"--solution {solution}: {path} stores {stored} solution(s) for network "
                              f"frame {f.network_frame} (0..{stored - 1})")
