"""One stage run over a network file, frame by frame (the pattern of MDAnalysis's
``AnalysisBase``): the frames a user selects, each analysed in turn, the results handed
to the stage's writer as they come.

A stage subclasses :class:`FrameAnalysis` and defines ``single_frame(index, frame)``
(one result item, ``(network_frame_index, strain, contacts, ...)``, in the layout of its
result file's writer) and ``write(output, items)``; ``prepare()`` runs once before the
first frame, ``summary()`` says what was done.  ``run(output)`` drives them: the forces,
the backbone and the pebble game (``python -m analysis forces | backbone | rigidity``)
are three subclasses of this one loop.
"""

from analysis.io.checks import OptionError
from analysis.io.network import Network, NetworkFormatError, iter_network, read_network, read_strains
from analysis.io.paths import check_inputs, check_outputs


def select_frames(text, n_frames, where):
    """'all' | 'last' | 'every:K' (0, K, 2K, ... and the last) | 'K,K,...' (negative K
    counts from the end) -> sorted frame indices of a file of ``n_frames`` frames."""
    if text in ("all", None):
        return list(range(n_frames))
    if text == "last":
        return [n_frames - 1]
    if text.startswith("every:"):
        try:
            step = int(text[6:])
        except ValueError:
            step = 0
        if step < 1:
            raise OptionError("--frames", text, "every:K with K an integer >= 1")
        return sorted(set(range(0, n_frames, step)) | {n_frames - 1})
    try:
        picked = [int(t) for t in text.split(",")]
    except ValueError:
        raise OptionError("--frames", text, "all, last, every:K or K,K,... (frame indices)") from None
    out = []
    for k in picked:
        kk = k + n_frames if k < 0 else k
        if not 0 <= kk < n_frames:
            raise NetworkFormatError(f"{where}: frame {k} requested; the file has frames 0..{n_frames - 1}")
        if kk in out:
            raise OptionError("--frames", text, "each frame once",
                              f"--frames {text}: frame {kk} is asked for twice")
        out.append(kk)
    return sorted(out)


def _unchanged(items, total):
    return items


def _silent(line):
    pass


class FrameAnalysis:
    """The selected frames of ``network``, analysed one by one.

    ``frames``: a selection of :func:`select_frames`; ``strain_min``: keep only the
    selected frames with strain >= it.  ``progress(items, total)`` wraps the frame loop
    (a progress bar), ``report(line)`` receives one line per frame.  With ``read_first``
    (class attribute) every selected frame is read and validated before the first is
    analysed (a bad frame costs no solve); otherwise one frame is held at a time.
    """

    read_first = True

    def __init__(self, network, frames="all", strain_min=None, progress=None, report=None, inputs=()):
        check_inputs(network, *inputs)
        self.network, self.inputs = network, [network, *inputs]
        self.dim, self.attrs, strains = read_strains(network)
        self.strains = strains
        indices = select_frames(frames, len(strains), network)
        if strain_min is not None:
            indices = [k for k in indices if strains[k] >= strain_min]
            if not indices:
                raise NetworkFormatError(f"{network}: no frame of --frames {frames} has "
                                         f"strain >= --strain-min {strain_min}")
        self.indices, self.progress, self.report = indices, progress or _unchanged, report or _silent
        self.n_written = 0

    def where(self, index):
        return f"{self.network}: /frames/{index}"

    def prepare(self, frames):
        """Once, before the first frame (``frames``: the Network read, or None)."""

    def single_frame(self, index, frame):
        raise NotImplementedError

    def write(self, output, items):
        raise NotImplementedError

    def run(self, output):
        """Analyse the frames into ``output`` (refused before any work if it is an input)."""
        check_outputs([output], self.inputs)
        frames = None
        if self.read_first:
            frames = Network(dim=self.dim, attrs=self.attrs,
                             frames=read_network(self.network, frames=self.indices).frames)
        self.prepare(frames)
        stream = frames.frames if frames is not None else iter_network(self.network, self.indices)
        items = (self.single_frame(index, frame)
                 for index, frame in self.progress(zip(self.indices, stream), len(self.indices)))
        self.n_written = self.write(output, items)
        return self
