"""A panel's figures as PNG images, redrawn fast: what moves is drawn over a kept background.

A panel redraws the same figure after every slider change. Most of it (axes, ticks, labels,
titles, the layout that places them) does not change; only some lines, bands and labels move.
:func:`set_moving` names those artists. :func:`figure_png` then draws the rest once, keeps the
pixels, and later draws only the moving artists over a copy of them — matplotlib's blitting,
done on the Agg canvas. The kept pixels are used only while nothing else in the figure has
changed: any change to an artist that is not moving (a new axis limit, a title) marks the
figure stale, and the next PNG is drawn whole (and its background kept anew).

Text is most of what a redraw over the kept background costs (a legend's layout and glyphs
took ~20 ms each on the slow test machine, a curve ~1 ms). So a moving text or legend that
looks as it did when last drawn, over the same background, and that no other moving artist can
reach is pasted back as the pixels it drew then (:func:`_draw_moving`), which are the pixels a
new drawing gives.
"""

import base64
import io
import math
import weakref

#: Figure → weak references to its moving artists (an artist holds its figure: a strong one would
#: keep every figure ever drawn alive here), figure → (canvas size, dpi, kept background), and
#: figure → {moving text or legend: (its look, the pixels it drew)}, kept with the background.
_MOVING = weakref.WeakKeyDictionary()
_BACKGROUND = weakref.WeakKeyDictionary()
_STAMPS = weakref.WeakKeyDictionary()


def set_moving(fig, artists):
    """Name the artists of ``fig`` that change between redraws; :func:`figure_png` draws them last.

    Moving artists are drawn in order of their ``zorder`` over everything else, so include a
    legend that must stay above moving lines. Changing one of them does not mark the figure
    stale (matplotlib's ``animated`` artists), so the background is kept; a moving legend's
    texts move with it (new labels are drawn over the kept background too).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    artists : iterable of matplotlib.artist.Artist
        Artists of ``fig``; they replace any named before.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> fig = Figure(figsize=(2, 1))
    >>> (line,) = fig.subplots().plot([0, 1], [0, 1])
    >>> set_moving(fig, [line]); line.get_animated()
    True
    >>> set_moving(fig, [line, fig.axes[0].legend(["y = x"])]); _ = figure_png(fig)
    >>> fig.axes[0].get_legend().get_texts()[0].set_text("y = 1 - x"); fig.stale
    False
    """
    from matplotlib.legend import Legend
    artists = list(artists)
    for artist in artists:
        artist.set_animated(True)
        if isinstance(artist, Legend):  # drawn by the legend: they need not be named, only kept from staling
            for text in artist.get_texts():
                text.set_animated(True)
    _MOVING[fig] = [weakref.ref(artist) for artist in sorted(artists, key=lambda artist: artist.get_zorder())]
    _BACKGROUND.pop(fig, None)
    _STAMPS.pop(fig, None)


def figure_png(fig, dpi=100):
    """The PNG bytes of a figure, drawn once on its Agg canvas (its layout engine fits it: no tight box).

    ``savefig`` lays a figure with a layout engine out in a drawing pass of its own before it
    draws it; drawing the canvas lays it out and draws it in one pass. With moving artists
    (:func:`set_moving`) and nothing else changed since the last call, only they are drawn,
    over the kept background. The PNG is compressed fast (level 1): about a tenth larger,
    about half the encoding time.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    dpi : float
        Pixels per inch; a figure of another dpi is drawn at this one and left at its own.

    Returns
    -------
    bytes

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> fig = Figure(figsize=(2, 1))
    >>> (line,) = fig.subplots().plot([0, 1], [0, 1])
    >>> set_moving(fig, [line])
    >>> first = figure_png(fig)
    >>> line.set_ydata([1, 0]); fig.stale      # a moving artist leaves the background valid
    False
    >>> figure_png(fig) != first, figure_png(fig)[:4]
    (True, b'\\x89PNG')
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    kept = fig.dpi
    if kept != dpi:
        fig.dpi = dpi
    try:
        moving = [artist for artist in (ref() for ref in _MOVING.get(fig, ())) if artist is not None]
        size = (canvas.get_width_height(physical=True), dpi)
        background = _BACKGROUND.get(fig)
        if moving and background is not None and background[0] == size and not fig.stale:
            canvas.restore_region(background[1])
        else:
            _from_the_grid(fig)
            canvas.draw()  # everything but the moving artists; the layout engine runs here
            if moving:
                _BACKGROUND[fig] = (size, canvas.copy_from_bbox(fig.bbox))
                _STAMPS[fig] = weakref.WeakKeyDictionary()
        _draw_moving(canvas, moving, _STAMPS.get(fig))
        fig.stale = False  # all drawn (a legend's draw marks its axes stale, as Figure.draw's own pass does)
        image = Image.frombuffer("RGBA", size[0], canvas.buffer_rgba())
        buffer = io.BytesIO()
        image.save(buffer, format="png", compress_level=1, dpi=(dpi, dpi))
    finally:
        if kept != dpi:
            fig.dpi = kept
            _BACKGROUND.pop(fig, None)
            _STAMPS.pop(fig, None)
    return buffer.getvalue()


def _draw_moving(canvas, moving, stamps):
    """Draw the moving artists in order over the background; paste back a text or legend that looks the same.

    A visible text or legend (:func:`_look`) whose pixels no other moving artist can reach —
    outside the clip box of every moving artist that is not text, and apart from the other
    kept texts — is kept after drawing as the pixels of its box, keyed by its look. Drawn again
    with the same look over the same background (``stamps`` is emptied with the background),
    those pixels are what a drawing gives, so they are pasted instead. With a moving artist
    that is not clipped (it may draw anywhere), nothing is kept.

    Parameters
    ----------
    canvas : matplotlib.backends.backend_agg.FigureCanvasAgg
        Holding the background (kept pixels restored, or a whole drawing).
    moving : list of matplotlib.artist.Artist
        In drawing order.
    stamps : weakref.WeakKeyDictionary or None
        Artist → (look, pixels); None keeps nothing.
    """
    renderer = canvas.get_renderer()
    others = [artist for artist in moving if _look(artist) is None]
    reach = [artist.get_clip_box() if artist.get_clip_on() else None for artist in others if artist.get_visible()]
    if any(box is None for box in reach):
        stamps = None
    boxes = []
    for artist in moving:
        look = None if stamps is None else _look(artist)
        kept = None if look is None else stamps.get(artist)
        if kept is not None and kept[0] == look:
            canvas.restore_region(kept[2])
            boxes.append((artist, kept[1]))
            continue
        artist.draw(renderer)
        if look is None:
            continue
        box = artist.get_window_extent(renderer).padded(2)
        stamps.pop(artist, None)
        if box.width > 2 and box.height > 2 and not any(box.overlaps(clip) for clip in reach):
            stamps[artist] = (look, box, canvas.copy_from_bbox(box))
            boxes.append((artist, box))
    for k, (artist, box) in enumerate(boxes):   # overlapping kept texts would paste over each other
        if any(box.overlaps(other) for j, (_, other) in enumerate(boxes) if j != k):
            stamps.pop(artist, None)


def _look(artist):
    """What the pixels of a visible moving text or legend depend on beyond the background; None for others.

    A text: its string, where it sits on the canvas, its colour, font, angle, alignment and
    alpha (a text with a box patch, or an annotation's arrow, is not kept). A legend: where it
    is anchored and the looks of its texts (its handles are copies, made with it).

    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> _look(ax.title)[0], _look(ax.plot([0, 1])[0])
    ('', None)
    """
    from matplotlib.legend import Legend
    from matplotlib.text import Text
    if not artist.get_visible():
        return None
    if isinstance(artist, Legend):
        return ("legend", artist._loc, artist.get_bbox_to_anchor().bounds,
                tuple(_text_look(text, placed=False) for text in artist.get_texts()))
    if type(artist) is Text and artist.get_bbox_patch() is None:
        return _text_look(artist)
    return None


def _text_look(text, placed=True):
    """A text's string, colour, font, angle, alignment and alpha, and (``placed``) its place on the canvas."""
    from matplotlib.colors import to_rgba
    where = tuple(text.get_transform().transform(text.get_unitless_position())) if placed else ()
    return (text.get_text(), where, to_rgba(text.get_color()), hash(text.get_fontproperties()), text.get_rotation(),
            text.get_horizontalalignment(), text.get_verticalalignment(), text.get_alpha(), text.get_visible())


def _from_the_grid(fig):
    """Put the axes of a figure with a layout engine back where their grid places them.

    The layout engine measures titles and legends where the axes now are and moves the axes to
    fit them (two passes, not to convergence), so a figure laid out before starts elsewhere than
    a new one and may end a fraction of a pixel apart; from the grid, the same figure always
    looks the same.
    """
    from matplotlib.layout_engine import PlaceHolderLayoutEngine
    if fig.get_layout_engine() is None or isinstance(fig.get_layout_engine(), PlaceHolderLayoutEngine):
        return  # the axes stay where they are
    for ax in fig.axes:
        spec = ax.get_subplotspec()
        if spec is not None and ax.get_in_layout():
            ax.set_position(spec.get_position(fig))
            ax.set_in_layout(True)  # set_position takes an axes out of the layout


def figures_png(figures, dpi=100):
    """One PNG, base64-encoded, of matplotlib figures stacked top to bottom (white between).

    Parameters
    ----------
    figures : sequence of matplotlib.figure.Figure
        At least one.
    dpi : float
        Pixels per inch.

    Returns
    -------
    str
        The PNG's bytes in base64 (ASCII), as a notebook's ``image/png`` output holds them.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> png = base64.b64decode(figures_png([Figure(figsize=(2, 1)), Figure(figsize=(3, 1))]))
    >>> png[:8] == b"\\x89PNG\\r\\n\\x1a\\n"
    True
    """
    from PIL import Image
    images = [figure_png(fig, dpi) for fig in figures]
    if len(images) > 1:
        tiles = [Image.open(io.BytesIO(png)).convert("RGB") for png in images]
        sheet = Image.new("RGB", (max(t.width for t in tiles), sum(t.height for t in tiles)), "white")
        top = 0
        for tile in tiles:
            sheet.paste(tile, (0, top))
            top += tile.height
        buffer = io.BytesIO()
        sheet.save(buffer, format="png")
        images = [buffer.getvalue()]
    return base64.b64encode(images[0]).decode("ascii")


#: The round values an axis widens to, per decade: 1, 1.5, 2, 3, 5, 7.5 times a power of ten.
ROUND_VALUES = (1.0, 1.5, 2.0, 3.0, 5.0, 7.5, 10.0)


def round_limit(value, up):
    """The next round value (:data:`ROUND_VALUES` times a power of ten) at or past ``value``.

    Parameters
    ----------
    value : float
    up : bool
        Round towards +∞ if True, else towards −∞.

    Returns
    -------
    float

    Examples
    --------
    >>> round_limit(38.2, up=True), round_limit(38.2, up=False), round_limit(-3.2, up=False)
    (50.0, 30.0, -5.0)
    """
    if value == 0:
        return 0.0
    if value < 0:
        return -round_limit(-value, not up)
    decade = 10.0 ** math.floor(math.log10(value))
    rounded = [mantissa * decade for mantissa in ROUND_VALUES]
    return min(r for r in rounded if r >= value) if up else max(r for r in rounded if r <= value)


def kept_limits(kept, low, high, margin=0.05):
    """Axis limits ``kept``, a side moved only where the data leave it.

    The side moves past the data by ``margin`` of their range, out to a round value
    (:func:`round_limit`), so a slider moved on step by step widens the axis seldom (each
    widening is a whole redraw, :func:`figure_png`), and the same data always give the same
    limits. ``kept = (inf, -inf)`` keeps nothing: round limits around the data.

    Parameters
    ----------
    kept : tuple of (float, float)
        The limits to keep, in the data's unit.
    low, high : float
        The data's smallest and largest value.
    margin : float
        Fraction of the data's range added past each end before rounding; 0 for an axis whose
        ends are the data's own (a time axis from the start to the end of a cycle).

    Returns
    -------
    tuple of (float, float)

    Examples
    --------
    >>> kept_limits((-5.0, 50.0), -1.0, 49.0), kept_limits((-5.0, 50.0), -1.0, 52.0)
    ((-5.0, 50.0), (-5.0, 75.0))
    >>> kept_limits((math.inf, -math.inf), -3.2, 39.9)   # 5 % of the range past each end
    (-7.5, 50.0)
    >>> kept_limits((math.inf, -math.inf), 0.0, 7.5, margin=0)   # a cycle's time: from its start to its end
    (0.0, 7.5)
    """
    lo, hi = kept
    span = (high - low) or abs(high) or 20.0  # a flat curve still gets an axis of some height
    pad = margin * span or (0.0 if high > low else 0.05 * span)
    return (lo if lo <= low else round_limit(low - pad, up=False),
            hi if high <= hi else round_limit(high + pad, up=True))
