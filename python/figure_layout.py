"""Overlapping text in a drawn matplotlib figure (used by the figure scripts' --check-layout).

layout_problems(fig) lists every pair of titles, axis labels, legends and free texts whose boxes
intersect, and every legend or free text that lies inside a plotting area, where it hides data.
"""


def _items(fig, renderer):
    items = []  # (name, bbox, is_annotation)

    def add(name, artist, annotation):
        if artist is None or not artist.get_visible():
            return
        if hasattr(artist, "get_text") and not artist.get_text():
            return
        items.append((name, artist.get_window_extent(renderer), annotation))

    add("suptitle", getattr(fig, "_suptitle", None), False)
    for i, t in enumerate(fig.texts):
        if t is not getattr(fig, "_suptitle", None):
            add(f"figure text '{t.get_text()}'", t, True)
    for i, leg in enumerate(fig.legends):
        add(f"figure legend {i}", leg, True)
    for i, ax in enumerate(fig.axes):
        for side, t in (("", ax.title), ("left ", ax._left_title), ("right ", ax._right_title)):
            add(f"axes {i} {side}title '{t.get_text()}'", t, False)
        add(f"axes {i} x label", ax.xaxis.label, False)
        add(f"axes {i} y label", ax.yaxis.label, False)
        for t in ax.texts:
            add(f"axes {i} text '{t.get_text()}'", t, True)
        add(f"axes {i} legend", ax.get_legend(), True)
    return items


def layout_problems(fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    items = _items(fig, renderer)
    problems = []
    for a in range(len(items)):
        for b in range(a + 1, len(items)):
            if items[a][1].overlaps(items[b][1]):
                problems.append(f"{items[a][0]} overlaps {items[b][0]}")
    for name, box, annotation in items:
        if annotation:
            for i, ax in enumerate(fig.axes):
                if box.overlaps(ax.bbox):
                    problems.append(f"{name} lies inside the plotting area of axes {i}")
    return problems
