"""The statistics Table 1 fixes in advance (issue 41; configs/experiments/paper.pbtxt's
`statistics`): a cell's mean with its standard error and Student-t 95%
interval, Welch's two-sample t-test, and Holm's step-down correction of a
family of p-values. Pure Python (Debian's python3 has no scipy here)."""
import math
import statistics


def _beta_continued_fraction(a, b, x):
    """The continued fraction of the regularized incomplete beta function (modified Lentz)."""
    tiny, eps = 1e-300, 1e-15
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 1000):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < eps:
            break
    return h


def regularized_beta(a, b, x):
    """I_x(a, b), for a, b > 0 and 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _beta_continued_fraction(a, b, x) / a
    return 1.0 - math.exp(log_front) * _beta_continued_fraction(b, a, 1.0 - x) / b


def t_two_sided_p(t, df):
    """P(|T| >= |t|) for Student's t with df (real, > 0) degrees of freedom."""
    return regularized_beta(df / 2.0, 0.5, df / (df + t * t))


def t_quantile(p, df):
    """The p quantile (0.5 < p < 1) of Student's t, by bisection on its tail."""
    lo, hi = 0.0, 1e3
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if t_two_sided_p(mid, df) / 2 > 1 - p else (lo, mid)
    return (lo + hi) / 2


def mean_interval(xs, level=0.95):
    """(mean, standard error, low, high) with the Student-t interval; se and bounds nan under 2 values."""
    m = statistics.fmean(xs)
    if len(xs) < 2:
        return m, math.nan, math.nan, math.nan
    se = statistics.stdev(xs) / math.sqrt(len(xs))
    half = t_quantile(0.5 + level / 2, len(xs) - 1) * se
    return m, se, m - half, m + half


def welch(xs, ys):
    """(t, Welch-Satterthwaite df, two-sided p) of mean(xs) - mean(ys); p nan when both are constant."""
    vx, vy = statistics.variance(xs) / len(xs), statistics.variance(ys) / len(ys)
    diff = statistics.fmean(xs) - statistics.fmean(ys)
    if vx + vy == 0:
        return (math.inf if diff else math.nan), math.nan, (0.0 if diff else math.nan)
    t = diff / math.sqrt(vx + vy)
    df = (vx + vy) ** 2 / (vx ** 2 / (len(xs) - 1) + vy ** 2 / (len(ys) - 1))
    return t, df, t_two_sided_p(t, df)


def holm(pvalues):
    """Holm's step-down adjusted p-values, in the order given (nan ones left out of the family)."""
    ranked = sorted((p, i) for i, p in enumerate(pvalues) if not math.isnan(p))
    adjusted = [math.nan] * len(pvalues)
    running = 0.0
    for rank, (p, i) in enumerate(ranked):
        running = max(running, min(1.0, (len(ranked) - rank) * p))
        adjusted[i] = running
    return adjusted
