"""Figures shared by several chapters (matplotlib).

Each function draws on an Axes (a new one when ``ax`` is None) and returns
it; labels carry units. Values are converted for display here only.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from railvib.params import thesis_defaults
>>> ax = mode_shapes(thesis_defaults())
>>> ax.get_xlabel()
'position along the body from the front end, x (m)'
>>> plt.close("all")
"""

from __future__ import annotations

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from . import beam
from .params import GRAVITY, VehicleParams

__all__ = ["psd_comparison", "time_responses", "mode_shapes", "body_outline", "curve_styles"]

#: Line styles of :func:`curve_styles`, per ten curves: the first ten alternate solid
#: and dash-dot, the next ten dash-dot-dot and dotted. The dashed line is left for
#: highlighted curves.
LINE_STYLES = (("-", "-."), ((0, (6, 2, 1, 2, 1, 2)), ":"))


def curve_styles(names, highlight=()) -> dict:
    """A colour and a line style for each of many curves on one axes.

    Colours follow matplotlib's ten-colour cycle (``tab10``) by position,
    and line styles :data:`LINE_STYLES`, so that neighbouring curves differ
    in both and a curve differs in style from the one ten places away, which
    has its colour (ten colours alone repeat from the eleventh curve on).

    Parameters
    ----------
    names : sequence of str
        The curves, in drawing order.
    highlight : sequence of str, optional
        Names drawn thick and dashed (a user's design beside the thesis's).

    Returns
    -------
    dict
        ``{name: {"color", "ls", "lw"}}``, keyword arguments of
        :meth:`matplotlib.axes.Axes.plot`.

    Examples
    --------
    >>> s = curve_styles([f"d{k}" for k in range(12)], highlight={"d3"})
    >>> s["d0"]["color"] == s["d10"]["color"], s["d0"]["ls"] == s["d10"]["ls"]
    (True, False)
    >>> s["d3"]["ls"], s["d3"]["lw"]
    ('--', 2.5)
    """
    colours = matplotlib.colormaps["tab10"].colors
    out = {}
    for k, name in enumerate(names):
        mine = name in highlight
        out[name] = {"color": colours[k % len(colours)],
                     "ls": "--" if mine else LINE_STYLES[(k // 10) % 2][k % 2],
                     "lw": 2.5 if mine else 1.3}
    return out



def psd_comparison(f, curves: dict, *, ax=None, title: str = "",
                   ylabel: str = "PSD ((m/s$^2$)$^2$/Hz)", xlim=(0.1, 30.0)):
    """Plot several power spectral densities on one semilog-y axes.

    Parameters
    ----------
    f : array_like
        Frequencies (Hz), shape ``(n_f,)``.
    curves : dict
        Maps a legend label to a PSD array of shape ``(n_f,)``, in the unit
        named by `ylabel`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new 7 x 3.6 in figure when None.
    title : str, optional
        Axes title.
    ylabel : str, optional
        Label of the y axis; the default suits accelerations.
    xlim : tuple of float, optional
        Frequency range shown (Hz).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    See Also
    --------
    railvib.assess.psd : Computes the spectra usually plotted here.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> f = np.linspace(0.1, 30.0, 300)
    >>> ax = psd_comparison(f, {"flat": np.ones_like(f)}, title="demo")
    >>> ax.get_title(), len(ax.lines)
    ('demo', 1)
    >>> plt.close("all")
    """
    ax = ax or plt.subplots(figsize=(7, 3.6))[1]
    for label, values in curves.items():
        ax.semilogy(f, values, label=label, lw=1.2)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(ylabel)
    ax.set_xlim(*xlim)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax


def time_responses(t, series: dict, *, ax=None, title: str = "", ylabel: str = "",
                   scale: float = 1.0):
    """Plot several time histories on one axes.

    Parameters
    ----------
    t : array_like
        Sample times (s), shape ``(N,)``.
    series : dict
        Maps a legend label to a signal of shape ``(N,)`` in SI units.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new 7 x 3.2 in figure when None.
    title : str, optional
        Axes title.
    ylabel : str, optional
        Label of the y axis, in the displayed unit.
    scale : float, optional
        Factor applied to every signal before drawing, e.g. 1000 for m to mm.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    See Also
    --------
    railvib.assess.pulse_response : Produces the usual input of this plot.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = time_responses([0.0, 1.0], {"defl": [0.001, 0.002]}, scale=1000)
    >>> ax.lines[0].get_ydata()          # mm
    array([1., 2.])
    >>> plt.close("all")
    """
    ax = ax or plt.subplots(figsize=(7, 3.2))[1]
    for label, values in series.items():
        ax.plot(t, np.asarray(values) * scale, label=label, lw=1.1)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def body_outline(p: VehicleParams, ax, y: float = 0.0):
    """Mark the bogie and centre positions on an axes along the body.

    Draws dashed vertical lines labelled x_L, x_C and x_R at the front
    bogie, the body centre and the rear bogie.

    Parameters
    ----------
    p : VehicleParams
        Supplies the three positions (m from the front end).
    ax : matplotlib.axes.Axes
        Axes whose x axis is the position along the body (m).
    y : float, optional
        Height of the labels, in data units.

    Returns
    -------
    matplotlib.axes.Axes
        `ax`, annotated.

    See Also
    --------
    mode_shapes, configuration

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from railvib.params import thesis_defaults
    >>> ax = body_outline(thesis_defaults(), plt.subplots()[1])
    >>> [t.get_text() for t in ax.texts]
    ['$x_L$', '$x_C$', '$x_R$']
    >>> plt.close("all")
    """
    for x, name in ((p.front_position, "$x_L$"), (p.centre_position, "$x_C$"),
                    (p.rear_position, "$x_R$")):
        ax.axvline(x, color="0.6", lw=0.8, ls="--")
        ax.annotate(name, (x, y), xytext=(3, 3), textcoords="offset points", color="0.3")
    return ax


def mode_shapes(p: VehicleParams, n_modes: int = 2, *, ax=None):
    """Plot the first free-free bending mode shapes along the body (Fig 4.2).

    Parameters
    ----------
    p : VehicleParams
        Supplies the body length (m) and the bogie positions.
    n_modes : int, optional
        Number of modes drawn.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new one when None.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on: one line per mode, the zero line and the marks of
        :func:`body_outline`.

    See Also
    --------
    railvib.beam.mode_shape : The plotted shapes.
    body_outline

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from railvib.params import thesis_defaults
    >>> ax = mode_shapes(thesis_defaults(), n_modes=3)
    >>> [line.get_label() for line in ax.lines[:3]]
    ['mode 1', 'mode 2', 'mode 3']
    >>> plt.close("all")
    """
    ax = ax or plt.subplots(figsize=(7, 3.2))[1]
    x = np.linspace(0.0, p.body_length, 541)
    for r in range(1, n_modes + 1):
        ax.plot(x, beam.mode_shape(r, x, p.body_length), label=f"mode {r}")
    ax.axhline(0.0, color="k", lw=0.6)
    body_outline(p, ax, y=-2.0)
    ax.set_xlabel("position along the body from the front end, x (m)")
    ax.set_ylabel(r"mode shape $\phi_r(x)$ (-)")
    ax.set_xlim(0, p.body_length)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


def percent_g(values):
    """Convert accelerations from m/s^2 to percent of gravity.

    Parameters
    ----------
    values : float or array_like
        Accelerations (m/s^2).

    Returns
    -------
    numpy.ndarray
        ``100 * values / GRAVITY`` (%g), same shape as `values`.

    See Also
    --------
    railvib.assess.to_display

    Examples
    --------
    >>> percent_g([0.0981, 0.1962])
    array([1., 2.])
    """
    return 100 * np.asarray(values) / GRAVITY


def bode(systems: dict, f, *, axes=None, title: str = "", inp=0, out=0):
    """Bode plot of one channel of several systems.

    Magnitude (dB) and unwrapped phase (deg) of the channel from input
    `inp` to output `out` of each system, against frequency in Hz.

    Parameters
    ----------
    systems : dict
        Maps a legend label to a ``control`` LTI system (StateSpace or
        TransferFunction).
    f : array_like
        Frequencies (Hz).
    axes : sequence of matplotlib.axes.Axes, optional
        Magnitude and phase axes; a new two-row figure when None.
    title : str, optional
        Title of the magnitude axes.
    inp, out : int, optional
        Input and output index of the channel drawn.

    Returns
    -------
    numpy.ndarray or sequence of matplotlib.axes.Axes
        `axes`, or the two new axes ``(magnitude, phase)``.

    See Also
    --------
    railvib.assess.frequency_response

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import control
    >>> axes = bode({"lag": control.tf([1], [1, 1])}, [0.1, 1.0, 10.0])
    >>> axes[0].get_ylabel(), axes[1].get_xlabel()
    ('magnitude (dB)', 'frequency (Hz)')
    >>> plt.close("all")
    """
    import control

    if axes is None:
        _, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    w = 2 * np.pi * np.asarray(f, float)
    for label, sys in systems.items():
        resp = control.frequency_response(sys, w)
        h = np.asarray(resp.complex).reshape(sys.noutputs, sys.ninputs, -1)[out, inp]
        axes[0].semilogx(f, 20 * np.log10(np.abs(h)), label=label)
        axes[1].semilogx(f, np.degrees(np.unwrap(np.angle(h))), label=label)
    axes[0].set_ylabel("magnitude (dB)")
    axes[1].set_ylabel("phase (deg)")
    axes[1].set_xlabel("frequency (Hz)")
    axes[0].set_title(title)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend()
    return axes


def configuration(p: VehicleParams, actuators, sensors, *, ax=None, title: str = ""):
    """Draw a piezo actuator and sensor configuration on the body.

    The body is a thick bar from 0 to ``p.body_length``; actuators are red
    squares above it, sensors blue triangles below it and the two bogies
    black dots.

    Parameters
    ----------
    p : VehicleParams
        Supplies the body length and the bogie positions (m).
    actuators : sequence of float
        Actuator centre positions from the front end (m).
    sensors : sequence of float
        Sensor centre positions from the front end (m).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new flat figure when None.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    See Also
    --------
    body_outline

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from railvib.params import thesis_defaults
    >>> ax = configuration(thesis_defaults(), [6.0, 13.5], [13.5])
    >>> [float(x) for x in ax.lines[1].get_xdata()]     # actuators, m
    [6.0, 13.5]
    >>> plt.close("all")
    """
    ax = ax or plt.subplots(figsize=(7, 1.4))[1]
    ax.plot([0, p.body_length], [0, 0], color="0.3", lw=6, solid_capstyle="butt")
    ax.plot(list(actuators), [0.25] * len(actuators), "s", color="tab:red", ms=7, label="actuator")
    ax.plot(list(sensors), [-0.25] * len(sensors), "^", color="tab:blue", ms=7, label="sensor")
    for x in (p.front_position, p.rear_position):
        ax.plot([x], [-0.55], "o", color="k", ms=9)
    ax.set_xlim(-0.5, p.body_length + 0.5)
    ax.set_ylim(-0.9, 0.7)
    ax.set_yticks([])
    ax.set_xlabel("x (m)")
    ax.set_title(title, fontsize=9)
    return ax
