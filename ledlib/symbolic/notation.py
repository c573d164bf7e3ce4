"""The paper's notation for reading closed forms: c_23 for cos(q2 + q3), s_4 for sin q4.
"""


import sympy as sp


def paper_notation(expr, labels=None):
    """Replace cos/sin of joint-angle sums by the paper's symbols c_23, s_234 (for display only).

    Parameters
    ----------
    expr : sympy expression or Matrix
    labels : dict, optional
        Symbol → label text. Default: ``q<j>`` → ``"<j>"``, e.g. ``cos(q2 + q3)`` → ``c_{23}``;
        a lock angle ``q<j>_0`` → ``"<j>^{0}"``; other symbols keep their names.

    Returns
    -------
    sympy expression or Matrix
        With new Symbols named ``c_{23}``, ``s_{4}``; not for computing.

    Examples
    --------
    >>> q2, q3 = sp.symbols("q2 q3", real=True)
    >>> paper_notation(sp.cos(q2 + q3) ** 2 + sp.sin(q2))
    c_{23}**2 + s_{2}
    """
    labels = dict(labels or {})

    def label(s):
        if s in labels:
            return labels[s]
        name = s.name
        if name.startswith("q") and name[1:].isdigit():
            return name[1:]
        if name.startswith("q") and name.endswith("_0") and name[1:-2].isdigit():
            return name[1:-2] + "^{0}"  # a locked joint's angle q2_0 → 2⁰
        return name

    def symbol(f):
        arg = f.args[0]
        terms = sorted(arg.as_ordered_terms(), key=lambda t: sorted(x.name for x in t.free_symbols))
        text = ""
        for t in terms:
            coeff, rest = t.as_coeff_Mul()
            if not rest.is_Symbol or abs(coeff) != 1:
                return None
            text += ("-" if coeff < 0 else "") + label(rest)
        return sp.Symbol(("c" if isinstance(f, sp.cos) else "s") + "_{" + text + "}")

    mapping = {}
    for f in (expr.atoms(sp.sin, sp.cos)):
        s = symbol(f)
        if s is not None:
            mapping[f] = s
    return expr.xreplace(mapping)
