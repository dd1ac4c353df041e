"""Writes the import-torch test fixture with the real PyTorch: a homework-style checkpoint of a
seeded MiniUNet (`{"model_state_dict": ...}`) and its logits on a fixed 1 x 3 x 32 x 32 input
(`x[c, y, x] = (0.37 * (c * 1024 + y * 32 + x)) mod 1`), as float32 little-endian raw.

    python3 benches/make_torch_fixture.py tests/fixtures/torch
"""

import os
import sys

import torch

sys.path.insert(0, os.path.dirname(__file__))
from mini_unet_torch import MiniUNet  # noqa: E402


def main(out_dir):
    torch.manual_seed(1234)
    model = MiniUNet().eval()
    os.makedirs(out_dir, exist_ok=True)
    torch.save({"model_state_dict": model.state_dict(), "epoch": 0}, os.path.join(out_dir, "mini_unet.ckpt"))
    i = torch.arange(3 * 32 * 32, dtype=torch.float64)
    x = torch.remainder(0.37 * i, 1.0).float().reshape(1, 3, 32, 32)
    with torch.no_grad():
        y = model(x)
    with open(os.path.join(out_dir, "mini_unet_logits_32.f32"), "wb") as f:
        f.write(y.numpy().astype("<f4").tobytes())
    print("wrote", out_dir, tuple(y.shape), float(y.sum()))


if __name__ == "__main__":
    main(sys.argv[1])
