"""A network frame with its results, as the per-particle and per-contact arrays a viewer
shows (the records of ``analysis.io.export``).

Per contact, from a force file (one stored solution, ``solution``): ``force_normal``
f_n, ``force_tangential`` |f_t|, ``force`` |F_c| and ``load_bearing`` (1 where |F_c| >
LOAD_BEARING x the solution's scale, as the statistics count it). An unjammed frame has
F = 0; a frame whose balance failed has NaN forces. From a backbone file: ``backbone``
(1 where the contact is in the load-bearing backbone). Per particle: ``contacts`` (its
contact count); from a rigidity file (2D): ``rigidity`` (0 floppy or in a rigid cluster
of fewer than 5 discs, 1 rigid, 2 over-constrained, as the paper's Fig. 5(c)) and
``rigid_cluster`` (its cluster's index, -1 none); from a backbone file ``backbone``.
"""

import numpy as np

from analysis.forces.ensemble import LOAD_BEARING
from analysis.io.backbone_file import read_backbone
from analysis.io.force_file import read_forces
from analysis.io.network import NetworkFormatError, read_network
from analysis.io.rigidity_file import read_rigidity
from analysis.io.table import read_table
from analysis.observables.force_distribution import force_magnitudes
from analysis.observables.force_series import force_series
from analysis.observables.jamming import jamming_transition
from analysis.rigidity.clusters import disc_classes
from analysis.io.statuses import SOLVED, UNJAMMED


def _matching(result, frame, path, index):
    contacts = np.asarray(result.contacts).reshape(-1, 2)
    if contacts.shape != frame.contacts.shape or not np.array_equal(contacts, frame.contacts):
        raise NetworkFormatError(f"{path}: frame for network frame {index} has {len(contacts)} contacts that "
                                 f"are not the network's {frame.n_contacts}: not made from this network")


def force_arrays(result, frame, solution=0):
    """Per-contact force arrays of one force-file frame."""
    C = frame.n_contacts
    normal = np.asarray(result.normal).reshape(-1, C)
    status = result.status
    if normal.shape[0] == 0:
        value = 0.0 if status == UNJAMMED else np.nan
        zero = np.full(C, value)
        return {"force_normal": zero, "force_tangential": zero, "force": zero,
                "load_bearing": np.zeros(C, np.int64)}
    k = min(int(solution), normal.shape[0] - 1)
    fn = normal[k]
    ft = np.linalg.norm(np.asarray(result.tangential).reshape(normal.shape[0], C, -1)[k], axis=1)
    mag = np.hypot(fn, ft)
    scale = float(np.asarray(result.scale).reshape(-1)[k])
    return {"force_normal": fn, "force_tangential": ft, "force": mag,
            "load_bearing": (mag > LOAD_BEARING * scale).astype(np.int64)}


def frame_record(frame, forces=None, backbone=None, rigidity=None, solution=0, where=None):
    """One export record: the network frame and, where given, its result frames (dicts of
    read_forces / read_backbone / read_rigidity) for the same network frame."""
    path, index = where or ({}, 0)      # (result file paths by kind, network frame): for messages
    particle = {"contacts": np.bincount(frame.contacts.ravel(), minlength=frame.n_particles).astype(np.int64)}
    contact = {}
    if forces is not None:
        _matching(forces, frame, path.get("forces", ""), index)
        contact.update(force_arrays(forces, frame, solution))
    if backbone is not None:
        _matching(backbone, frame, path.get("backbone", ""), index)
        contact["backbone"] = np.asarray(backbone.contact).astype(np.int64)
        particle["backbone"] = np.asarray(backbone.particle).astype(np.int64)
    if rigidity is not None:
        _matching(rigidity, frame, path.get("rigidity", ""), index)
        particle["rigidity"] = disc_classes(rigidity.site_cluster, rigidity.overconstrained).astype(np.int64)
        particle["rigid_cluster"] = np.asarray(rigidity.site_cluster).astype(np.int64)
    return {"position": frame.position, "radius": frame.radius, "box_lengths": frame.box_lengths,
            "box_tilt": frame.box_tilt, "strain": frame.strain, "contacts": frame.contacts,
            "branch": frame.branch, "particle": particle, "contact": contact}


def showcase_frames(strain, mean_force):
    """Indices (into a force series) of the frame just before the BCM jamming strain, the
    jamming strain itself and the last frame (the steady state); fewer when the run never
    jams or is jammed from the first frame."""
    strain = np.asarray(strain, float)
    t = jamming_transition(strain, mean_force)
    last = len(strain) - 1
    if t.kind != "found":
        return [last]
    at = int(np.flatnonzero(strain == t.strain)[0])
    return sorted({max(at - 1, 0), at, last})


SHOWCASE_LABELS = ("before jamming", "at the jamming strain", "steady state")


def showcase_records(forces_path, backbone_path, network_path):
    """(records, labels) of one run's showcase frames (``showcase_frames``) that its
    backbone file also holds, as ``frame_record``s with forces and backbone."""
    series = force_series(forces_path)
    force_frames = read_forces(forces_path).frames
    backbones = {f.network_frame: f for f in read_backbone(backbone_path).frames}
    picked = [force_frames[k] for k in showcase_frames(series["strain"], series["mean_force"])]
    picked = [f for f in picked if f.network_frame in backbones]
    network = read_network(network_path, frames=[f.network_frame for f in picked])
    records = [frame_record(frame, forces=f, backbone=backbones[f.network_frame])
               for f, frame in zip(picked, network.frames)]
    labels = list(SHOWCASE_LABELS) if len(records) == 3 else ["frame"] * len(records)
    return records, labels


def overlay_panels(rigidity_path, forces_path, series_path, network_path, n_panels):
    """Up to ``n_panels`` frames spread evenly over those both the rigidity and the force
    file hold: dict(frame, rigidity, force (|F_c| of the first solution, None unless
    solved), strain, z (Z_all))."""
    rig_frames = read_rigidity(rigidity_path).frames
    forces = {f.network_frame: f for f in read_forces(forces_path).frames}
    series = read_table(series_path)
    common = [r for r in rig_frames if r.network_frame in forces]
    pick = [common[int(k)] for k in np.linspace(0, len(common) - 1, min(n_panels, len(common)))]
    network = read_network(network_path, frames=[r.network_frame for r in pick])
    panels = []
    for r, frame in zip(pick, network.frames):
        f = forces[r.network_frame]
        mag = force_magnitudes(f.normal, f.tangential)[0] if f.status == SOLVED else None
        panels.append({"frame": frame, "rigidity": r, "force": mag, "strain": frame.strain,
                       "z": series["z_all"][r.network_frame]})
    return panels
