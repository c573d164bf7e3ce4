"""Simplification of small pieces of a closed form: angle sums, squares, signs, common factors.

The derivation (:mod:`ledlib.symbolic.derivation`) simplifies every piece on its own as it is
made and keeps the shortest form: fewest sin/cos evaluations, then fewest operations.
"""


import sympy as sp
from sympy.simplify.fu import TR10i


def _multiple_angles(expr):
    """Arguments of sin/cos with a symbol counted more than once (2·q2 + q3)."""
    found = set()
    for f in expr.atoms(sp.sin, sp.cos):
        coeffs = f.args[0].as_coefficients_dict()
        if any(abs(c) > 1 for c in coeffs.values() if c.is_Rational):
            found.add(f.args[0])
    return found


def _angle_sums(expr):
    """Expand, then merge products of cos/sin back into functions of angle sums.

    Merges that would create multiple angles (``s_2 c_23 + c_2 s_23 → sin(2 q_2 + q_3)``) are
    refused: the products read better.
    """
    expr = sp.expand(expr)
    if not expr.has(sp.sin, sp.cos):
        return expr
    merged = sp.expand(TR10i(expr))
    return expr if _multiple_angles(merged) - _multiple_angles(expr) else merged


def pythagoras(expr):
    """sin(x)² → 1 − cos(x)² (so that sin² + cos² collapses), then :func:`_angle_sums`."""
    expr = sp.expand(expr)
    squares = {p: (1 - sp.cos(p.base.args[0]) ** 2) ** (p.exp // 2) * sp.sin(p.base.args[0]) ** (p.exp % 2)
               for p in expr.atoms(sp.Pow)
               if isinstance(p.base, sp.sin) and p.exp.is_Integer and p.exp >= 2}
    return _angle_sums(expr.xreplace(squares)) if squares else _angle_sums(expr)


def _flip_signs(expr):
    """(−x)² → x² and (−a − b)·c → −(a + b)·c, for reading."""
    def negative_sum(e):
        return e.is_Add and e.could_extract_minus_sign()

    expr = expr.replace(lambda e: e.is_Pow and e.exp.is_even and negative_sum(e.base),
                        lambda e: (-e.base) ** e.exp)

    def flip(e):
        sign, factors = 1, []
        for f in e.args:
            if negative_sum(f):
                sign, f = -sign, -f
            factors.append(f)
        return sign * sp.Mul(*factors)

    return expr.replace(lambda e: e.is_Mul and any(negative_sum(f) for f in e.args), flip)


def _common_factor(expr):
    """Pull out the symbols every term shares, leaving the numbers inside: m4 l4 (l4/3 + l3 c4/2)."""
    if not expr.is_Add:
        return expr
    powers = None
    for term in expr.args:
        mine = {}
        for factor in sp.Mul.make_args(term):
            base, exp = factor.as_base_exp()
            if base.is_Symbol and exp.is_Integer and exp > 0:
                mine[base] = exp
        powers = mine if powers is None else {b: min(e, mine[b]) for b, e in powers.items() if b in mine}
        if not powers:
            return expr
    common = sp.Mul(*(b**e for b, e in powers.items()))
    return common * sp.Add(*(sp.expand(t / common) for t in expr.args), evaluate=False)


def _trig_count(expr):
    return sum(1 for e in sp.preorder_traversal(expr) if isinstance(e, (sp.sin, sp.cos)))


def shortest(expr):
    """The shortest of the product form and the expanded, angle-summed forms of a small piece.

    Shortest means fewest sin/cos evaluations, then fewest operations.
    """
    if expr == 0 or not expr.free_symbols:
        return expr
    summed = _angle_sums(expr)
    candidates = [_flip_signs(expr), summed, _common_factor(summed)]
    if expr.has(sp.sin):
        candidates.append(pythagoras(expr))
    return min(candidates, key=lambda e: (_trig_count(e), sp.count_ops(e), len(str(e))))
