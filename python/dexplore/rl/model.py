"""The MARVEL-style policy in PyTorch, for training (needs the ``learn`` extra).

The same network as cpp/planners/marvel_policy.cc, which runs it with Eigen:
a per-node encoder (two ReLU layers), one masked self-attention layer with a
residual connection, a per-node logit head, and (training only) a value head
on the mean of the node embeddings. ``export_npz`` writes the weights in the
layout the C++ side reads; a test checks both forward passes agree to 1e-5."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Dict, Tuple

import numpy as np

try:
    import torch
    from torch import nn
except ImportError as err:  # pragma: no cover - exercised only without the extra
    raise ImportError("training the marvel policy needs PyTorch: pip install 'dexplore[learn]'") from err

from ..io import write_atomic
from ..policy_file import FEATURE_NAMES, FORMAT


class MarvelNet(nn.Module):
    def __init__(self, features: int = len(FEATURE_NAMES), hidden: int = 32):
        super().__init__()
        self.features, self.hidden = features, hidden
        self.enc1 = nn.Linear(features, hidden)
        self.enc2 = nn.Linear(hidden, hidden)
        self.att_q = nn.Linear(hidden, hidden, bias=False)
        self.att_k = nn.Linear(hidden, hidden, bias=False)
        self.att_v = nn.Linear(hidden, hidden, bias=False)
        self.att_o = nn.Linear(hidden, hidden)
        self.head1 = nn.Linear(hidden, hidden)
        self.head2 = nn.Linear(hidden, 1)
        self.value1 = nn.Linear(hidden, hidden)
        self.value2 = nn.Linear(hidden, 1)
        nn.init.zeros_(self.head2.weight)  # start uniform over the real nodes
        nn.init.zeros_(self.head2.bias)

    def forward(self, x: "torch.Tensor", mask: "torch.Tensor") -> Tuple["torch.Tensor", "torch.Tensor"]:
        """x (B, K, F) float, mask (B, K) bool -> logits (B, K) (-inf on padding), value (B,)."""
        h = torch.relu(self.enc1(x))
        h = torch.relu(self.enc2(h))
        scores = self.att_q(h) @ self.att_k(h).transpose(-1, -2) / math.sqrt(self.hidden)
        scores = scores.masked_fill(~mask[:, None, :], float("-inf"))
        h2 = h + self.att_o(torch.softmax(scores, dim=-1) @ self.att_v(h))
        logits = self.head2(torch.relu(self.head1(h2))).squeeze(-1)
        logits = logits.masked_fill(~mask, float("-inf"))
        m = mask.unsqueeze(-1).to(h2.dtype)
        pooled = (h2 * m).sum(1) / m.sum(1).clamp(min=1.0)
        value = self.value2(torch.relu(self.value1(pooled))).squeeze(-1)
        return logits, value

    def arrays(self) -> Dict[str, np.ndarray]:
        """The weights in the .npz layout (x @ W + b, W of shape (in, out))."""
        def w(layer):
            return np.ascontiguousarray(layer.weight.detach().cpu().numpy().T, dtype=np.float32)

        def b(layer):
            return layer.bias.detach().cpu().numpy().astype(np.float32)

        return {
            "format": np.array([FORMAT], np.int64), "features": np.array([self.features], np.int64),
            "enc1_w": w(self.enc1), "enc1_b": b(self.enc1), "enc2_w": w(self.enc2), "enc2_b": b(self.enc2),
            "att_q": w(self.att_q), "att_k": w(self.att_k), "att_v": w(self.att_v),
            "att_o": w(self.att_o), "att_o_b": b(self.att_o),
            "head1_w": w(self.head1), "head1_b": b(self.head1), "head2_w": w(self.head2), "head2_b": b(self.head2),
            "value1_w": w(self.value1), "value1_b": b(self.value1), "value2_w": w(self.value2),
            "value2_b": b(self.value2),
        }


def export_npz(model: MarvelNet, path: "str | Path") -> Path:
    """Writes the policy file (atomically: a reader never sees half a file)."""
    import io

    buffer = io.BytesIO()
    np.savez(buffer, **model.arrays())
    return write_atomic(Path(path), buffer.getvalue())
