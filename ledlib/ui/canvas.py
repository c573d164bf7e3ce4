"""A panel's figures as PNG images, redrawn fast: what moves is drawn over a kept background.

A panel redraws the same figure after every slider change. Most of it (axes, ticks, labels,
titles, the layout that places them) does not change; only some lines, bands and labels move.
:func:`set_moving` names those artists. :func:`figure_png` then draws the rest once, keeps the
pixels, and later draws only the moving artists over a copy of them — matplotlib's blitting,
done on the Agg canvas. The kept pixels are used only while nothing else in the figure has
changed: any change to an artist that is not moving (a new axis limit, a title) marks the
figure stale, and the next PNG is drawn whole (and its background kept anew) — or, on a figure
whose axes cannot move (no layout engine: :func:`ledlib.ui.limits.fixed_grid`), only the axes
that changed, each over its own wiped box, when those boxes reach nothing else.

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
#: Figure → {its axes, legends and texts: the box each drew, in pixels}, for redrawing an axes alone.
_BOXES = weakref.WeakKeyDictionary()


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
    _BOXES.pop(fig, None)


def figure_png(fig, dpi=100):
    """The PNG bytes of a figure, drawn once on its Agg canvas (its layout engine fits it: no tight box).

    ``savefig`` lays a figure with a layout engine out in a drawing pass of its own before it
    draws it; drawing the canvas lays it out and draws it in one pass. With moving artists
    (:func:`set_moving`) and nothing else changed since the last call, only they are drawn,
    over the kept background. The PNG is compressed fast (level 1): about a tenth larger,
    about half the encoding time; an opaque figure's is RGB.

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
        kept_background = moving and background is not None and background[0] == size
        if kept_background:
            canvas.restore_region(background[1])
        if kept_background and fig.stale and _redraw_axes_alone(canvas, fig):
            _BACKGROUND[fig] = (size, canvas.copy_from_bbox(fig.bbox))
        elif not kept_background or fig.stale:
            _from_the_grid(fig)
            canvas.draw()  # everything but the moving artists; the layout engine runs here
            if moving:
                _BACKGROUND[fig] = (size, canvas.copy_from_bbox(fig.bbox))
                _STAMPS[fig] = weakref.WeakKeyDictionary()
                if _fixed(fig):   # its axes can be redrawn alone: where each draws
                    _BOXES[fig] = _boxes(fig, canvas.get_renderer())
        _draw_moving(canvas, moving, _STAMPS.get(fig))
        fig.stale = False  # all drawn (a legend's draw marks its axes stale, as Figure.draw's own pass does)
        for ax in fig.axes:
            ax.stale = False
        image = Image.frombuffer("RGBA", size[0], canvas.buffer_rgba())
        if _opaque(fig):
            image = image.convert("RGB")   # the same picture, a quarter fewer bytes to compress and send
        buffer = io.BytesIO()
        image.save(buffer, format="png", compress_level=1, dpi=(dpi, dpi))
    finally:
        if kept != dpi:
            fig.dpi = kept
            _BACKGROUND.pop(fig, None)
            _STAMPS.pop(fig, None)
            _BOXES.pop(fig, None)
    return buffer.getvalue()


def _opaque(fig):
    """True if every pixel of the figure is opaque: its face is (what is drawn over it keeps it so)."""
    from matplotlib.colors import to_rgba
    return fig.patch.get_visible() and to_rgba(fig.patch.get_facecolor(), fig.patch.get_alpha())[3] == 1.0


def _boxes(fig, renderer):
    """Where each visible part of a figure (its axes with their labels, its legends and texts) draws, in pixels."""
    from matplotlib.axes import Axes
    return weakref.WeakKeyDictionary(   # its parts hold the figure: weakly kept, they cannot keep it alive
        {child: (child.get_tightbbox(renderer) if isinstance(child, Axes) else child.get_window_extent(renderer))
         for child in fig.get_children() if child is not fig.patch and child.get_visible()})


def _redraw_axes_alone(canvas, fig):
    """Over the restored background, redraw only the axes of a figure that changed; False: draw it whole.

    An axes whose limits (or anything else of its own) changed is redrawn by itself, its old box
    wiped to the figure's colour, when the figure has no layout engine (its axes stay where they
    are: no new tick label can move them), when nothing but axes changed, and when the boxes it
    drew before and draws now reach nothing else of the figure (checked after the drawing; where
    they do, the caller draws the figure whole over it). Those pixels are the ones a whole
    drawing gives.
    """
    import numpy as np
    from matplotlib.axes import Axes
    from matplotlib.colors import to_rgba
    boxes = _BOXES.get(fig)
    if boxes is None or not _fixed(fig):
        return False
    stale = [child for child in fig.get_children() if child.stale]
    if not stale or not all(isinstance(child, Axes) and child in boxes for child in stale):
        return False
    if not _opaque(fig) or fig.patch.get_linewidth():
        return False   # a wiped box is the patch's opaque face only where the patch has no edge
    pixels = np.asarray(canvas.buffer_rgba())
    face = np.round(255 * np.array(to_rgba(fig.patch.get_facecolor()))).astype(np.uint8)
    renderer = canvas.get_renderer()
    regions = {}
    for ax in stale:
        x0, y0, x1, y1 = (int(v) for v in _pixels(boxes[ax], boxes[ax], fig).extents)
        pixels[pixels.shape[0] - y1:pixels.shape[0] - y0, x0:x1] = face
        ax.draw(renderer)
        new = ax.get_tightbbox(renderer)
        regions[ax] = (new, _pixels(boxes[ax], new, fig))
    for ax, (_, region) in regions.items():
        others = [box for child, box in boxes.items() if child not in regions]
        others += [other for child, (_, other) in regions.items() if child is not ax]
        if any(region.overlaps(box) for box in others):
            return False
    stamps = _STAMPS.get(fig) or {}
    for ax, (new, region) in regions.items():
        boxes[ax] = new
        for artist, (_, box, _) in list(stamps.items()):
            if box.overlaps(region):   # its kept pixels hold the old background
                stamps.pop(artist, None)
    return True


def _fixed(fig):
    """True if no layout engine moves the figure's axes when it is drawn."""
    from matplotlib.layout_engine import PlaceHolderLayoutEngine
    return fig.get_layout_engine() is None or isinstance(fig.get_layout_engine(), PlaceHolderLayoutEngine)


def _pixels(old, new, fig):
    """The whole pixels covering two boxes and 2 px around them, inside the figure."""
    from matplotlib.transforms import Bbox
    box = Bbox.union([old, new]).padded(2)
    width, height = fig.bbox.width, fig.bbox.height
    return Bbox([[max(0.0, math.floor(box.x0)), max(0.0, math.floor(box.y0))],
                 [min(width, math.ceil(box.x1)), min(height, math.ceil(box.y1))]])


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
    looks = [_look(artist, renderer) for artist in moving]
    reach = [artist.get_clip_box() if artist.get_clip_on() else None
             for artist, look in zip(moving, looks, strict=True) if look is None and artist.get_visible()]
    if any(box is None for box in reach):
        stamps = None
    boxes = []
    for artist, look in zip(moving, looks, strict=True):
        look = None if stamps is None else look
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


def _look(artist, renderer):
    """What the pixels of a visible moving text or legend depend on beyond the background; None for others.

    A text: its string, where it sits on the canvas, its colour, font, angle, alignment and
    alpha (a text with a box patch is not kept). An annotation without an arrow, drawn wherever
    its point is (no annotation clip), is a text placed for ``renderer`` as its drawing places
    it; others are not kept. A legend: where it is anchored and the looks of its texts (its handles
    are copies, made with it).

    >>> from matplotlib.backends.backend_agg import FigureCanvasAgg
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> renderer = FigureCanvasAgg(ax.figure).get_renderer()
    >>> name = ax.annotate("P", (0.5, 1.0), xycoords=("data", "axes fraction"))
    >>> _look(ax.title, renderer)[0], _look(name, renderer)[0], _look(ax.plot([0, 1])[0], renderer)
    ('', 'P', None)
    """
    from matplotlib.legend import Legend
    from matplotlib.text import Annotation, Text
    if not artist.get_visible():
        return None
    if isinstance(artist, Legend):
        return ("legend", artist._loc, artist.get_bbox_to_anchor().bounds,
                tuple(_text_look(text, placed=False) for text in artist.get_texts()))
    if type(artist) is Annotation and artist.arrow_patch is None and artist.get_bbox_patch() is None:
        clip = artist.get_annotation_clip()
        if clip or (clip is None and artist.xycoords == "data"):
            return None   # drawn only while its point is inside its axes: not kept
        artist.update_positions(renderer)
        return _text_look(artist)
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
    if _fixed(fig):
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
