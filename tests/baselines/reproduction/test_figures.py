"""The paper's figures as the docs show them: no legend over a panel, nothing cut off."""

from __future__ import annotations

import pytest

from baselines import plots


def _overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_no_legend_of_the_papers_figures_covers_a_panel(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    from baselines import reproduction as R

    checked = []
    save = plots.save_figure

    def check_then_save(fig, path):
        if fig.get_layout_engine() is None:
            fig.tight_layout()
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        frame = fig.bbox.padded(1.0)
        axes = [ax for ax in fig.axes if ax.get_visible()]
        for ax in axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            box = legend.get_window_extent(renderer)
            assert frame.x0 <= box.x0 and box.x1 <= frame.x1, f"{path}: legend cut off"
            assert frame.y0 <= box.y0 and box.y1 <= frame.y1, f"{path}: legend cut off"
            for other in axes:
                assert not _overlap(box, other.get_window_extent(renderer)), (
                    f"{path}: a legend over a panel"
                )
            checked.append(path)
        return save(fig, path)

    monkeypatch.setattr(plots, "save_figure", check_then_save)
    R.reproduce(tmp_path, plots=True, realistic=False)
    assert len({str(p) for p in checked}) >= 8  # the figures with legends, each checked
