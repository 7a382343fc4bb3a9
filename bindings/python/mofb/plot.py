"""Front-versus-reference figures with matplotlib (python3-matplotlib).

No pyplot state is touched unless you pass your own axes: figures are matplotlib.figure.Figure
objects that save without a display.
"""
from __future__ import annotations

import os
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _arrays
from .extract import ExtractionResult

_STYLES = (
    ("reference", dict(marker="o", s=90, facecolors="none", edgecolors="black", label="reference")),
    ("archive", dict(marker="x", s=40, color="tab:orange", label="archive")),
    ("selected", dict(marker=".", s=60, color="tab:blue", label="selected")),
)


def draw_front(ax: Any, result: ExtractionResult, objectives: Tuple[int, int] = (0, 1),
               show_archive: bool = True, title: Optional[str] = None) -> Any:
    """Draws the reference, archive and selected fronts of `result` on `ax`, over two of its
    objectives (positions in result.objectives), titled `title` (default: the environment)
    with the weights and the recovery count."""
    a, b = (_arrays.index(objectives[0], "objectives[0]", len(result.objectives)),
            _arrays.index(objectives[1], "objectives[1]", len(result.objectives)))
    sets = {"reference": result.reference_front,
            "archive": result.archive_front if show_archive else None,
            "selected": result.selected_front}
    for key, style in _STYLES:
        points = sets[key]
        if points is not None and len(points):
            ax.scatter(points[:, a], points[:, b], **style)
    ax.set_xlabel(result.objective_names[a])
    ax.set_ylabel(result.objective_names[b])
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    m = result.metrics["selected"]
    recovered = f", {m['recovered']}/{m['reference_size']} recovered" if m["has_reference"] else ""
    ax.set_title(f"{title if title is not None else result.env}: {len(result.weights)} weights"
                 f"{recovered}", fontsize=10)
    return ax


def fronts(results: Union[ExtractionResult, Sequence[ExtractionResult], Dict[str, ExtractionResult]],
           path: Optional[Union[str, "os.PathLike[str]"]] = None,
           objectives: Tuple[int, int] = (0, 1), show_archive: bool = True,
           dpi: int = 90) -> Any:
    """One panel per result (a dict's keys become titles); saved to `path` if given.
    Returns the matplotlib Figure."""
    from matplotlib.figure import Figure

    if isinstance(results, ExtractionResult):
        items = [(None, results)]
    elif isinstance(results, dict):
        items = list(results.items())
    else:
        items = [(None, r) for r in results]
    if not items or not all(isinstance(r, ExtractionResult) for _, r in items):
        raise TypeError("results must be one or more mofb.ExtractionResult")
    figure = Figure(figsize=(4.6 * len(items), 4.0))
    axes = np.atleast_1d(figure.subplots(1, len(items), squeeze=False)[0])
    for ax, (title, result) in zip(axes, items):
        draw_front(ax, result, objectives, show_archive, title)
    figure.tight_layout()
    if path is not None:
        figure.savefig(os.fspath(path), dpi=dpi)
    return figure
