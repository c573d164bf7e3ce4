"""Figures by kind — the arm (:mod:`~ledlib.viz.arm`), a drive (:mod:`~ledlib.viz.drive`), matrices and vectors
(:mod:`~ledlib.viz.matrices`), time series (:mod:`~ledlib.viz.series`), the workcell
(:mod:`~ledlib.viz.workcell`) and a designed arm to scale (:mod:`~ledlib.viz.design`).

Nothing here computes dynamics or creates a figure: the caller passes the numbers and an
``Axes`` (from ``plt.subplots`` in a notebook, or ``matplotlib.figure.Figure`` in a panel or a
test) and gets back the artists it drew. Joints and links are labelled from 1, as a person
reads them; array positions stay 0-based.
"""
