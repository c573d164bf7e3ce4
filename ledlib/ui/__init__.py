"""Interactive panels for the notebooks, each in three parts (STYLE.md point 7): a pure compute
function (unit-tested), a plot from :mod:`ledlib.viz`, and a :class:`~ledlib.ui.panel.Panel`
wiring explicit ipywidgets controls to the two, which runs its callback once with the
defaults so a headless run (nbval, the tests) exercises it. One module per notebook's panels.
Angles on sliders are in degrees, everything else in SI units.
"""
