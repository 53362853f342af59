"""Trains a tiny model for a few steps on the demo run's output (docs/python.md, "Training
with PyTorch"): HumanML3D features of every body the demo makes, in windows, with each
window's body (scale and bone lengths) as conditioning, through DataLoader(num_workers=2).

    PYTHONPATH=build/release/python /usr/bin/python3 tools/python/examples/train_tiny.py [--steps N] [--out DIR]

Without DIR/manifest.json it first runs configs/demo.yaml into DIR with the two artefacts
the dataset reads, npz and humanml3d, in place of the demo's own.
"""

import argparse
import math
import pathlib

import torch

import footfall
from footfall.torch import MotionDataset, collate

ROOT = pathlib.Path(__file__).resolve().parents[3]
DEMO_ARTEFACTS = "artefacts: [tensor, trajectory, bvh, stats]"


def demo_run(out):
    """configs/demo.yaml with outputs.artefacts [npz, humanml3d], into out."""
    text = (ROOT / "configs" / "demo.yaml").read_text()
    if DEMO_ARTEFACTS not in text:
        raise SystemExit(f"configs/demo.yaml no longer says '{DEMO_ARTEFACTS}'")
    out.mkdir(parents=True, exist_ok=True)
    config = out / "train-demo.yaml"
    config.write_text(text.replace(DEMO_ARTEFACTS, "artefacts: [npz, humanml3d]"))
    return footfall.run(config, input=[ROOT / "data"], out=out, threads=2)


class TinyModel(torch.nn.Module):
    """Predicts the next normalised feature row from the current one and the body."""

    def __init__(self, features, hidden=64):
        super().__init__()
        self.net = torch.nn.Sequential(torch.nn.Linear(features + 2, hidden), torch.nn.ReLU(),
                                       torch.nn.Linear(hidden, features))

    def forward(self, x, scale, mean_bone):
        body = torch.stack([scale, mean_bone], -1)[:, None, :].expand(-1, x.shape[1], -1)
        return x + self.net(torch.cat([x, body], -1))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "out" / "demo-train")
    parser.add_argument("--steps", type=int, default=50)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    if not (args.out / "manifest.json").exists():
        demo_run(args.out)

    torch.manual_seed(0)
    data = MotionDataset(args.out, features="humanml3d", window=16, stride=8, split="train", seed=0)
    loader = torch.utils.data.DataLoader(data, batch_size=16, shuffle=True, drop_last=True, collate_fn=collate,
                                         num_workers=args.workers, generator=torch.Generator().manual_seed(0))
    model = TinyModel(data.mean.shape[0])
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3)
    step = 0
    while step < args.steps:
        for batch in loader:
            x, mask = batch["features"], batch["mask"]
            # Mean bone length over each skeleton's real joints (bone_mask), in metres.
            mean_bone = (batch["bone_lengths"] * batch["bone_mask"]).sum(1) / batch["bone_mask"].sum(1)
            pred = model(x[:, :-1], batch["scale"], mean_bone)
            valid = (mask[:, :-1] & mask[:, 1:]).unsqueeze(-1)  # both rows real, not padding
            loss = ((pred - x[:, 1:]) ** 2 * valid).sum() / (valid.sum() * x.shape[-1])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            step += 1
            print(f"step {step} loss {loss.item():.4f}", flush=True)
            if not math.isfinite(loss.item()):
                raise SystemExit("the loss is not finite")
            if step == args.steps:
                break
    print(f"trained {step} steps on {len(data)} windows of {len(data.items)} items")


if __name__ == "__main__":
    main()
