"""Writes the PyTorch test fixtures with the real PyTorch, for a seeded MiniUNet on a fixed
1 x 3 x 32 x 32 input (`x[c, y, x] = (0.37 * (c * 1024 + y * 32 + x)) mod 1`):

- `mini_unet.ckpt`: a homework-style checkpoint (`{"model_state_dict": ...}`);
- `mini_unet_logits_32.f32`: its logits, float32 little-endian raw;
- `mini_unet_grads_32.json`: the homework loss (BCE with logits, mean) against a Gaussian target
  (sigma 1 px, peak 1, at x = 20, y = 11), each parameter's gradient (its L2 norm, sum and 64
  entries at evenly spaced flat indices), and the loss before each of four Adam (lr 1e-3) steps
  on that one example.

    python3 benches/make_torch_fixture.py tests/fixtures/torch
"""

import json
import os
import sys

import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(__file__))
from mini_unet_torch import MiniUNet  # noqa: E402

SAMPLES = 64


def fixed_input():
    i = torch.arange(3 * 32 * 32, dtype=torch.float64)
    return torch.remainder(0.37 * i, 1.0).float().reshape(1, 3, 32, 32)


def gaussian_target():
    yy, xx = torch.meshgrid(torch.arange(32.0), torch.arange(32.0), indexing="ij")
    return torch.exp(-((xx - 20.0) ** 2 + (yy - 11.0) ** 2) / 2.0).reshape(1, 1, 32, 32)


def gradients_and_steps(model, x, t):
    loss = F.binary_cross_entropy_with_logits(model(x), t)
    loss.backward()
    grads = {}
    for name, p in model.named_parameters():
        g = p.grad.detach().flatten().double()
        n = g.numel()
        idx = [k * n // SAMPLES for k in range(SAMPLES)]
        grads[name] = {
            "l2": float(g.norm()),
            "sum": float(g.sum()),
            "indices": idx,
            "values": [float(g[k]) for k in idx],
        }
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    losses = []
    for _ in range(4):
        opt.zero_grad()
        step_loss = F.binary_cross_entropy_with_logits(model(x), t)
        losses.append(step_loss.item())
        step_loss.backward()
        opt.step()
    return {"loss": loss.item(), "grads": grads, "adam_losses": losses}


def main(out_dir):
    torch.manual_seed(1234)
    model = MiniUNet().eval()
    os.makedirs(out_dir, exist_ok=True)
    torch.save({"model_state_dict": model.state_dict(), "epoch": 0}, os.path.join(out_dir, "mini_unet.ckpt"))
    x = fixed_input()
    with torch.no_grad():
        y = model(x)
    with open(os.path.join(out_dir, "mini_unet_logits_32.f32"), "wb") as f:
        f.write(y.numpy().astype("<f4").tobytes())
    reference = gradients_and_steps(model, x, gaussian_target())
    reference["torch"] = torch.__version__
    with open(os.path.join(out_dir, "mini_unet_grads_32.json"), "w") as f:
        json.dump(reference, f)
    print("wrote", out_dir, tuple(y.shape), float(y.sum()), "loss", reference["loss"])


if __name__ == "__main__":
    main(sys.argv[1])
