"""Policy folders that are safe to open: weights as tensors, everything else as JSON.

Why: policies are shared between researchers, and a pickle runs code when it is opened. A
policy folder (written by ``coop-sa train-arbiter``) holds

- ``policy.pt``: the network's ``state_dict`` only, read with ``torch.load(weights_only=True)``
  (torch's allow-list: tensors and plain containers; nothing is imported or called);
- ``arbiter.json``: the algorithm, game and training settings, and what the network is built
  from (``"network"``: its observation space bounds and shape, its number of actions, the
  policy keyword arguments), format ``coop-sa-policy/2``.

The network is rebuilt from the JSON and the weights loaded into it, strictly. A file in the
old format (Stable-Baselines3's ``policy.save``, a pickle of the constructor's arguments, as
coop-sa wrote before) or any other file that needs unpickling is refused with one line; if
you trust it, ``convert_policy`` (``coop-sa train-arbiter --convert DIR``) rewrites it once.
"""

from __future__ import annotations

import importlib
import json
import pickle
import shutil
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError, PluginError

POLICY_FILE, META_FILE = "policy.pt", "arbiter.json"
FORMAT = "coop-sa-policy/2"
MAX_META_BYTES = 1 << 20


def rl_import(what: str):
    """A module of the rl extra (Stable-Baselines3, sb3-contrib), or one line saying so."""
    try:
        return importlib.import_module(what)
    except ImportError as exc:  # pragma: no cover - the rl extra is part of make install
        raise PluginError(f"the learned arbiter needs the rl extra (pip install "
                          f"'coop-sa[rl]'): {exc}") from None


def policy_class(algo: str):
    """The class of the network an algorithm trains (what a policy file holds)."""
    if algo == "recurrent-ppo":
        return rl_import("sb3_contrib.common.recurrent.policies").RecurrentActorCriticPolicy
    if algo == "ppo":
        return rl_import("stable_baselines3.common.policies").ActorCriticPolicy
    if algo == "dqn":
        return rl_import("stable_baselines3.dqn.policies").DQNPolicy
    raise ParameterError(f"unknown algorithm {algo!r}; choose recurrent-ppo, ppo or dqn")


def _space_json(policy: Any) -> dict:
    box, actions = policy.observation_space, policy.action_space
    low, high = np.asarray(box.low, dtype=float), np.asarray(box.high, dtype=float)
    uniform = low.size and np.all(low == low.flat[0]) and np.all(high == high.flat[0])
    return {"observation_shape": list(box.shape),
            "observation_low": float(low.flat[0]) if uniform else low.tolist(),
            "observation_high": float(high.flat[0]) if uniform else high.tolist(),
            "n_actions": int(actions.n)}


def save_policy(folder: Path, policy: Any, meta: dict) -> None:
    """Write ``policy``'s weights and ``meta`` (plus the network description) to ``folder``."""
    import torch

    folder.mkdir(parents=True, exist_ok=True)
    torch.save({k: v.detach().cpu() for k, v in policy.state_dict().items()},
               str(folder / POLICY_FILE))
    meta = {**meta, "format": FORMAT, "network": _space_json(policy)}
    (folder / META_FILE).write_text(json.dumps(meta, indent=2) + "\n")


def read_meta(folder: Path) -> dict:
    """The folder's ``arbiter.json``, checked: a clear line for a missing or bad file."""
    meta_path, policy_path = folder / META_FILE, folder / POLICY_FILE
    if not meta_path.is_file() or not policy_path.is_file():
        raise ParameterError(f"{folder}: not a policy folder (needs {META_FILE} and "
                             f"{POLICY_FILE}; make one with coop-sa train-arbiter)")
    if meta_path.stat().st_size > MAX_META_BYTES:
        raise ParameterError(f"{meta_path}: larger than {MAX_META_BYTES} bytes")
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
        if not isinstance(meta, dict) or not isinstance(meta["algo"], str):
            raise TypeError("not an object with a string 'algo'")
    except (json.JSONDecodeError, UnicodeDecodeError, KeyError, TypeError) as exc:
        raise ParameterError(f"{meta_path}: bad policy metadata: {exc}") from None
    return meta


def _convert_hint(folder: Path) -> str:
    return (f"if you trust it, convert it once with: coop-sa train-arbiter --convert {folder}")


def _network(meta: dict, meta_path: Path) -> dict:
    if meta.get("format") != FORMAT or not isinstance(meta.get("network"), dict):
        raise ParameterError(f"{meta_path}: a policy folder of an older format (no "
                             f"'network' description); {_convert_hint(meta_path.parent)}")
    net = meta["network"]
    try:
        shape = tuple(int(n) for n in net["observation_shape"])
        n_actions = int(net["n_actions"])
        low, high = net["observation_low"], net["observation_high"]
        if not shape or min(shape) < 1 or n_actions < 1:
            raise ValueError("empty shape or no actions")
    except (KeyError, TypeError, ValueError) as exc:
        raise ParameterError(f"{meta_path}: bad 'network' description: {exc}") from None
    return {"shape": shape, "n_actions": n_actions, "low": low, "high": high}


def _weights(policy_path: Path) -> dict:
    import torch

    try:
        weights = torch.load(str(policy_path), map_location="cpu", weights_only=True)
    except pickle.UnpicklingError:
        raise ParameterError(f"{policy_path}: not a weights-only file (it needs unpickling, "
                             "which can run code); "
                             f"{_convert_hint(policy_path.parent)}") from None
    except (RuntimeError, OSError, EOFError, ValueError) as exc:
        raise ParameterError(f"{policy_path}: cannot read the weights: {exc}") from None
    if not isinstance(weights, dict) or not all(
            isinstance(k, str) and isinstance(v, torch.Tensor) for k, v in weights.items()):
        raise ParameterError(f"{policy_path}: not a state_dict (names -> tensors); "
                             f"{_convert_hint(policy_path.parent)}")
    return weights


@lru_cache(maxsize=8)
def load_policy(path: str, mtime: float) -> tuple[Any, dict]:
    """The network and metadata of a policy folder, without unpickling anything (cached per
    process until the file changes)."""
    from gymnasium import spaces

    folder = Path(path)
    meta = read_meta(folder)
    net = _network(meta, folder / META_FILE)
    weights = _weights(folder / POLICY_FILE)
    import torch

    torch.set_num_threads(1)   # one small network per decision: threads only add overhead
    ones = np.ones(net["shape"], np.float32)
    box = spaces.Box(low=np.asarray(net["low"], np.float32) * ones,
                     high=np.asarray(net["high"], np.float32) * ones, dtype=np.float32)
    kwargs = meta.get("hyperparameters", {}).get("policy_kwargs", {})
    try:
        policy = policy_class(meta["algo"])(observation_space=box,
                                            action_space=spaces.Discrete(net["n_actions"]),
                                            lr_schedule=lambda _: 0.0, **kwargs)
        policy.load_state_dict(weights, strict=True)
    except (ValueError, KeyError, RuntimeError, TypeError) as exc:
        raise ParameterError(f"{folder / POLICY_FILE}: cannot load the {meta['algo']} "
                             f"policy: {exc}") from None
    policy.set_training_mode(False)
    return policy, meta


def convert_policy(folder: Path) -> Path:
    """Rewrite a trusted policy folder of the old format (Stable-Baselines3's ``policy.save``
    pickle) as weights plus JSON; the old file is kept as ``policy.pt.old``. This is the one
    place coop-sa unpickles a policy, and only when the user asks for it."""
    import torch

    folder = Path(folder)
    meta = read_meta(folder)
    path = folder / POLICY_FILE
    try:
        saved = torch.load(str(path), map_location="cpu", weights_only=False)  # noqa: S614
        kwargs = meta.get("hyperparameters", {}).get("policy_kwargs", {})
        policy = policy_class(meta["algo"])(**{**saved["data"], **kwargs})
        policy.load_state_dict(saved["state_dict"])
    except (pickle.UnpicklingError, KeyError, TypeError, RuntimeError, EOFError) as exc:
        raise ParameterError(f"{path}: not a Stable-Baselines3 policy file: {exc}") from None
    shutil.copy2(path, folder / (POLICY_FILE + ".old"))
    save_policy(folder, policy, {k: v for k, v in meta.items() if k not in ("format",
                                                                             "network")})
    return folder
