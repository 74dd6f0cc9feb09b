"""What a Glide learner's critic expects along a whole glide: ``python -m glider_rl.cli.critic TRIAL_DIR [...]``.

``TRIAL_DIR`` is a ``glider-benchmark`` trial folder (``trials/Glide_ppo_seed1``). Its policy flies
the whole glide from the launch on the env it trained on, and each altitude band gets the
critic's mean value, the mean discounted return that followed, and the error between them
(``glider_rl.evaluation.critic``), in the reward's units (km for the ``glide`` reward).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tabulate import tabulate

from glider_rl.cli.runner import HelpFormatter, command, fail
from glider_rl.common.records import write_text
from glider_rl.common.termination import INTERRUPTED_STATUS, stopped_by
from glider_rl.evaluation.critic import trial, value_bands, values_along, whole_glide

PROG = "python -m glider_rl.cli.critic"


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=HelpFormatter)
    parser.add_argument("trial", type=Path, help="a glider-benchmark trial folder of the Glide")
    parser.add_argument("--launch", default="LC1", help="the launch the glide starts from")
    parser.add_argument("--condition", default="calm", help="the glide's condition")
    parser.add_argument("--seed", type=int, default=0, help="the episode's seed (the condition's draws)")
    parser.add_argument("--band-ft", type=float, default=4000.0, help="the altitude band's height (ft)")
    parser.add_argument("--out", type=Path, help="also write every step (value, reward, return) to this CSV")
    return parser


@command("critic")
def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.seed < 0:
            raise ValueError(f"--seed must be a non-negative integer, got {args.seed}")
        policy, env_kwargs = trial(args.trial, args.launch)
        steps = values_along(policy, whole_glide(env_kwargs, args.launch, args.condition), args.seed)
        table = value_bands(steps, args.band_ft)
    except (OSError, ValueError) as error:
        return fail("critic", error)
    except KeyboardInterrupt:
        print(f"critic: {stopped_by()}; nothing was written", file=sys.stderr)
        return INTERRUPTED_STATUS
    print(f"{args.trial}: {len(steps)} steps from {args.launch} ({args.condition}), ended by "
          f"{steps.attrs['termination']}; value and return in the reward's units")
    print(tabulate(table, headers="keys", showindex=False, floatfmt=".2f"))
    if args.out:
        write_text(args.out, steps.to_csv(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
