"""How a figure is printed in a summary or a message: fixed decimals, or three significant digits once large.

A torque of an absurd but valid input (a 1e300 kg payload) is correct and linear in it; printed
with fixed decimals it would be 300 digits long.
"""


def amount(value, decimals=1):
    """``value`` with ``decimals`` decimals, or in three significant digits from a million up.

    Parameters
    ----------
    value : float
    decimals : int
        Decimals below a million in magnitude.

    Returns
    -------
    str

    Examples
    --------
    >>> amount(59.94), amount(0.1234, 3), amount(-2.0e300), amount(1234567.0), amount(float("nan"))
    ('59.9', '0.123', '-2e+300', '1.23e+06', 'nan')
    """
    return f"{value:.{decimals}f}" if abs(value) < 1e6 else f"{value:.3g}"
