"""The one per-frame driver (analysis.io.frame_analysis): frame selection, the strain
filter, and the same items in the same order whether the frames are read first or
streamed."""

import numpy as np
import pytest

from analysis.io.checks import OptionError
from analysis.io.frame_analysis import FrameAnalysis, select_frames
from analysis.io.network import Network, NetworkFormatError, write_network
from tests.networks import triangular_lattice


@pytest.mark.parametrize("text, expected", [
    ("all", [0, 1, 2, 3, 4, 5, 6]), ("last", [6]), ("every:3", [0, 3, 6]), ("every:4", [0, 4, 6]),
    ("5,-7,2", [0, 2, 5]), ("-1", [6]),
])
def test_frame_selection(text, expected):
    assert select_frames(text, 7, "f.h5") == expected


@pytest.mark.parametrize("text, error", [
    ("every:0", OptionError), ("every:x", OptionError), ("1,x", OptionError), ("2,2", OptionError),
    ("7", NetworkFormatError), ("-8", NetworkFormatError),
])
def test_bad_frame_selections_are_refused(text, error):
    with pytest.raises(error):
        select_frames(text, 7, "f.h5")


class ContactCount(FrameAnalysis):
    """The number of contacts of each frame, written as text."""

    def single_frame(self, index, frame):
        self.report(f"frame {index}")
        return index, frame.strain, frame.n_contacts

    def write(self, output, items):
        rows = list(items)
        output.write_text("\n".join(f"{k} {s:.6g} {c}" for k, s, c in rows))
        return len(rows)


class Streamed(ContactCount):
    read_first = False


@pytest.fixture
def network_file(tmp_path):
    frames = []
    for k, p in enumerate((1.0, 0.9, 0.8, 0.7, 0.6)):        # fewer contacts as bonds are removed
        f = triangular_lattice(6, 6)
        f.contacts = f.contacts[: int(p * len(f.contacts))]
        f.branch = f.branch[: len(f.contacts)]
        f.strain = 0.01 * k
        frames.append(f)
    path = tmp_path / "net.h5"
    write_network(path, Network(dim=2, frames=frames, attrs={}))
    return path


def test_read_first_and_streamed_give_the_same_items(network_file, tmp_path):
    lines = []
    a = ContactCount(network_file, "every:2", report=lines.append).run(tmp_path / "a.txt")
    b = Streamed(network_file, "every:2").run(tmp_path / "b.txt")
    assert a.n_written == b.n_written == 3 and lines == ["frame 0", "frame 2", "frame 4"]
    assert (tmp_path / "a.txt").read_text() == (tmp_path / "b.txt").read_text()
    counts = [int(line.split()[2]) for line in (tmp_path / "a.txt").read_text().splitlines()]
    assert counts == sorted(counts, reverse=True) and counts[0] == 108     # 6 x 6 discs, 6 contacts each


def test_strain_filter_and_progress_wrapper(network_file, tmp_path):
    seen = []

    def progress(items, total):
        seen.append(total)
        return items

    run = ContactCount(network_file, "all", strain_min=0.025, progress=progress).run(tmp_path / "c.txt")
    strains = [float(line.split()[1]) for line in (tmp_path / "c.txt").read_text().splitlines()]
    assert run.indices == [3, 4] and seen == [2] and np.allclose(strains, [0.03, 0.04])
    with pytest.raises(NetworkFormatError, match="strain >= --strain-min 1"):
        ContactCount(network_file, "all", strain_min=1.0)


def test_an_output_that_is_the_input_is_refused_before_any_frame(network_file):
    lines = []
    with pytest.raises(OptionError, match="refusing to write over it"):
        ContactCount(network_file, report=lines.append).run(network_file)
    assert lines == []
