"""Writes cpobu-layout.json, the Foxglove layout for the bridge's topics
(lcm_foxglove.py), with the SDK's layout types: the ego camera with ground
truth and detections, three helper frames as they arrived with their lost
stripes, the road in 3D, and plots of the deadline margin, the estimated
error rates and the per-link delivery. Re-run after changing topics:
  $CPOBU_HOME/venv/bin/python tools/foxglove_bridge/make_layout.py"""
import os

import foxglove.layouts as fl

EGO = 0
HELPERS = (3, 5, 7)          # shown at start; pick others in each panel's settings
ALL_HELPERS = range(1, 11)   # the demo scenario's volunteers


def image(topic, annotations, title):
    return fl.ImagePanel(title=title, config=fl.ImageConfig(image_mode=fl.ImageModeConfig(
        image_topic=topic, synchronize=False,
        annotations={t: fl.ImageAnnotationSettings(visible=True) for t in annotations})))


def plot(title, series):
    return fl.PlotPanel(title=title, config=fl.PlotConfig(
        paths=[fl.PlotSeries(value=v, label=l) for v, l in series], show_legend=True))


def split(direction, *items):
    return fl.SplitContainer(direction=direction, items=[fl.SplitItem(content=c) for c in items])


def layout():
    ego = image(f"/camera/{EGO}/image", [f"/camera/{EGO}/ground_truth", f"/camera/{EGO}/detections"],
                f"ego {EGO} camera: ground truth (green), detections (orange)")
    helpers = [image(f"/ego/helper/{h}/image", [f"/ego/helper/{h}/lost", f"/camera/{h}/ground_truth",
                                                 f"/ego/helper/{h}/detections"],
                     f"helper {h} as it arrived: lost stripes (red)") for h in HELPERS]
    scene = fl.ThreeDeePanel(title="road: vehicles and fused pedestrians", config=fl.ThreeDeeConfig(
        follow_tf="world", topics={"/scene/vehicles": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
                                   "/scene/fused": fl.BaseRendererSceneUpdateTopicSettings(visible=True)}))
    margin = plot("decision vs deadline (µs)", [("/ego/cycle.total_us", "decision"),
                                                 ("/ego/cycle.deadline_us", "deadline"),
                                                 ("/ego/cycle.margin_us", "margin")])
    per = plot("estimated PER per candidate", [(f"/ego/cycle.candidates[:]{{id=={h}}}.per_est", f"helper {h}")
                                                for h in ALL_HELPERS])
    pdr = plot("PDR helper -> ego per second", [(f"/links.links[:]{{tx_id=={h}}}{{rx_id=={EGO}}}.pdr", f"{h} -> ego")
                                                 for h in ALL_HELPERS])
    cycle = fl.RawMessagesPanel(title="last cycle report", config=fl.RawMessagesConfig(topic_path="/ego/cycle"))
    return fl.Layout(content=split(
        "row",
        split("column", ego, scene),
        split("column", *helpers),
        split("column", margin, per, pdr, cycle)))


if __name__ == "__main__":
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cpobu-layout.json")
    with open(out, "w") as f:
        f.write(layout().to_json() + "\n")
    print(out)
