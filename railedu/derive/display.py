"""LaTeX views of derived results for the notebooks: the formula and what its symbols mean.

Each helper returns an ``IPython.display.Markdown`` (rendered by Jupyter, printable as
text elsewhere); ``latex_*`` return the bare LaTeX string.  Nothing is computed here.
"""
from __future__ import annotations

import sympy as sp


def _markdown(text: str):
    from IPython.display import Markdown
    return Markdown(text)


def latex_factored(matrix: sp.MatrixBase, factor=None) -> str:
    """LaTeX of factor * (matrix / factor), the factor kept in front (e.g. EI/L^3 [...])."""
    if factor is None:
        return sp.latex(matrix)
    inner = (matrix / factor).applyfunc(sp.simplify)
    return sp.latex(factor) + r"\," + sp.latex(inner)


def symbol_table(symbols: dict, used=None) -> str:
    """Markdown table | symbol | meaning [unit] | of the symbols in ``used`` (all if None)."""
    rows = ["| symbol | meaning [unit] |", "|---|---|"]
    for sym, meaning in symbols.items():
        if used is None or sym in used:
            rows.append(f"| ${sp.latex(sym)}$ | {meaning} |")
    return "\n".join(rows)


def _free(*exprs) -> set:
    out = set()
    for e in exprs:
        out |= sp.sympify(e).free_symbols
    return out


def show_matrix(name: str, matrix: sp.MatrixBase, factor=None, symbols: dict | None = None,
                note: str = ""):
    """$$name = factor [ ... ]$$ and the table of the symbols it contains."""
    text = f"$$ {name} = {latex_factored(matrix, factor)} $$"
    if note:
        text += "\n\n" + note
    if symbols:
        text += "\n\n" + symbol_table(symbols, _free(matrix))
    return _markdown(text)


def show_equation(lhs, rhs, symbols: dict | None = None, note: str = ""):
    """$$lhs = rhs$$ (sympy expressions or LaTeX strings) and the table of its symbols."""
    def tex(e):
        return e if isinstance(e, str) else sp.latex(e)
    text = f"$$ {tex(lhs)} = {tex(rhs)} $$"
    if note:
        text += "\n\n" + note
    if symbols:
        used = _free(*(e for e in (lhs, rhs) if not isinstance(e, str)))
        text += "\n\n" + symbol_table(symbols, used)
    return _markdown(text)


def show_vector(name: str, entries, symbols: dict | None = None, note: str = ""):
    """A column of expressions, one per line: name_i = entry_i."""
    lines = r" \\ ".join(f"{name}_{{{i + 1}}} &= {sp.latex(e)}" for i, e in enumerate(entries))
    text = f"$$ \\begin{{aligned}} {lines} \\end{{aligned}} $$"
    if note:
        text += "\n\n" + note
    if symbols:
        text += "\n\n" + symbol_table(symbols, _free(*entries))
    return _markdown(text)


def plain_coordinates(expr, coordinates):
    """Write q(t) as q, dq/dt as q-dot, d2q/dt2 as q-ddot (printing only): z_c(t) -> z_c."""
    swap = {}
    for order, mark in ((2, "ddot"), (1, "dot")):
        for q in coordinates:
            base, _, sub = q.func.__name__.partition("_")
            swap[sp.Derivative(q, (q.args[0], order))] = sp.Symbol(f"{base}{mark}_{sub}" if sub
                                                                   else f"{base}{mark}")
    for q in coordinates:
        swap[q] = sp.Symbol(q.func.__name__)
    return sp.sympify(expr).subs(swap)


def show_equations_of_motion(eq, note: str = ""):
    """Each of Lagrange's equations of a VehicleEquations, written as '... = 0'."""
    rows = r" \\ ".join(sp.latex(plain_coordinates(e, eq.coordinates)) + " &= 0" for e in eq.equations)
    text = f"$$ \\begin{{aligned}} {rows} \\end{{aligned}} $$"
    return _markdown(text + ("\n\n" + note if note else ""))


def show_lagrange(eq, note: str = ""):
    """T, V, D of a VehicleEquations and Lagrange's equation that turns them into M, C, K."""
    tex = lambda e: sp.latex(plain_coordinates(e, eq.coordinates))
    text = "\n".join([
        f"$$ T = {tex(sp.factor(eq.T))} $$",
        f"$$ V = {tex(eq.V)} $$",
        f"$$ D = {tex(sp.factor(eq.D))} $$",
        r"$$ \frac{d}{dt}\frac{\partial T}{\partial \dot q_i} - \frac{\partial T}{\partial q_i}"
        r" + \frac{\partial D}{\partial \dot q_i} + \frac{\partial V}{\partial q_i} = Q_i"
        r" \quad\Rightarrow\quad M\ddot q + C\dot q + K q = f_g + B F $$",
    ])
    if note:
        text += "\n\n" + note
    text += "\n\n" + symbol_table(eq.symbols)
    return _markdown(text)
