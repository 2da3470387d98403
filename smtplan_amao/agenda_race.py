"""Each search of a goal agenda raced on two cores: the same search with two z3 seeds.

Two whole agendas raced (``--encoding agenda,agenda-seed``) follow two paths: each
search starts where its own agenda's last plan ended, so the later searches differ
too, and the race answers when the faster path ends. Racing every search instead
(``agenda_race_seed``) keeps one path: the first plan of each search is the one the
next search starts from, and the loser is stopped. A search's time varies with the
seed (models differ, and with them the decoding, the rejections and the rational
lookaheads); a race per search takes the faster at every step.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable
from dataclasses import replace

from .backend_registry import takes_seed
from .encoding_config import EncodingConfig
from .outcome import Outcome
from .portfolio import available_cores, plan_portfolio


def race_search(
    config: EncodingConfig, backend: str, run: Callable[[EncodingConfig], Outcome]
) -> Outcome:
    """``run(config)``, raced against ``run`` with z3's seed ``agenda_race_seed`` when
    that is set, the back end takes a seed, there are two cores and this process may
    start others (a portfolio's member may not: it searches alone)."""
    seed = config.agenda_race_seed
    if not seed or not takes_seed(backend):
        return run(config)
    if available_cores() < 2 or multiprocessing.current_process().daemon:
        return run(config)
    other = replace(config, random_seed=seed)
    return plan_portfolio([config, other], run)[1]
