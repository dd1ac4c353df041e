"""PyTorch twin of pickmap's MiniUNet benchmark (`pickmap bench train`).

The homework's MiniUNet (same layers and parameter names), driven over stdin so the Rust benchmark
can interleave PyTorch and candle steps in one run:

    train  -> one batch-8 training step (forward, BCE with logits, backward, Adam 1e-3); prints seconds
    infer  -> one 8-image inference batch under no_grad; prints seconds
    quit   -> exit

It prints `ready <torch version> <threads>` once the model is built. Run it by hand with
`printf 'train\ninfer\nquit\n' | python3 benches/mini_unet_torch.py`.
"""

import sys
import time

import torch
import torch.nn as nn
import torch.nn.functional as F


class MiniUNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.inc = nn.Sequential(nn.Conv2d(3, 64, 3, padding=1), nn.ReLU())
        self.down1 = nn.Sequential(nn.MaxPool2d(2), nn.Conv2d(64, 128, 3, padding=1), nn.ReLU())
        self.down2 = nn.Sequential(nn.MaxPool2d(2), nn.Conv2d(128, 256, 3, padding=1), nn.ReLU())
        self.upconv1 = nn.ConvTranspose2d(256, 128, 2, stride=2)
        self.conv1 = nn.Sequential(nn.Conv2d(256, 128, 3, padding=1), nn.ReLU())
        self.upconv2 = nn.ConvTranspose2d(128, 64, 2, stride=2)
        self.conv2 = nn.Sequential(nn.Conv2d(128, 64, 3, padding=1), nn.ReLU())
        self.outc = nn.Conv2d(64, 1, 1)

    def forward(self, x):
        x_inc = self.inc(x)
        x_down1 = self.down1(x_inc)
        x_down2 = self.down2(x_down1)
        x_up1 = self.upconv1(x_down2)
        x_conv1 = self.conv1(torch.cat([x_up1, x_down1], dim=1))
        x_up2 = self.upconv2(x_conv1)
        x_conv2 = self.conv2(torch.cat([x_up2, x_inc], dim=1))
        return self.outc(x_conv2)


def main():
    torch.manual_seed(0)
    model = MiniUNet()
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    x = torch.rand(8, 3, 128, 128)
    y = (torch.rand(8, 1, 128, 128) > 0.999).float()
    print(f"ready {torch.__version__} {torch.get_num_threads()}", flush=True)
    for line in sys.stdin:
        cmd = line.strip()
        if cmd == "train":
            start = time.perf_counter()
            opt.zero_grad()
            loss = F.binary_cross_entropy_with_logits(model(x), y)
            loss.backward()
            opt.step()
            print(f"{time.perf_counter() - start:.6f}", flush=True)
        elif cmd == "infer":
            start = time.perf_counter()
            with torch.no_grad():
                torch.sigmoid(model(x))
            print(f"{time.perf_counter() - start:.6f}", flush=True)
        elif cmd == "quit":
            return
        else:
            print(f"unknown command {cmd!r}", file=sys.stderr, flush=True)
            sys.exit(2)


if __name__ == "__main__":
    main()
