"""Thin ipywidgets front-ends over the railedu library (no physics here)."""
from railedu.widgets.boef import ExplorerParts, ExplorerPlotData, explorer_plot_data, winkler_explorer

__all__ = ["ExplorerParts", "ExplorerPlotData", "explorer_plot_data", "winkler_explorer"]
