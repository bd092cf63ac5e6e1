"""Thin ipywidgets front-ends over the railedu library (no physics here)."""
from railedu.widgets.boef import ExplorerParts, ExplorerPlotData, explorer_plot_data, winkler_explorer

__all__ = ["ExplorerParts", "ExplorerPlotData", "explorer_plot_data", "winkler_explorer", "passage_explorer"]


def passage_explorer(*args, **kwargs):
    """The coupled-model explorer (railedu.widgets.passage); imported on use, it loads the solver."""
    from railedu.widgets.passage import passage_explorer as explorer
    return explorer(*args, **kwargs)
