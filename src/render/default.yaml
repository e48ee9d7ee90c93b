# Defaults of `ipbench render` (the one place they live; docs/render.md explains them). A scenario may override
# any key in a `render:` block, --set render.KEY=VALUE overrides the file, and --fps, --size, --layout override
# both. Every video's sidecar JSON (FILE.json beside FILE.mp4) echoes the values it was made with.
fps: 30                  # frames per second; a video has round(duration_s x fps) frames, frame k shows t = k / fps
size: 640x480            # one tile (one controller's view) in pixels, WxH, both even (H.264 4:2:0 needs that)
layout: grid             # grid: ceil(sqrt(n)) columns; row: all tiles side by side
codecs: [avc1, mp4v]     # FourCCs tried in order (OpenCV VideoWriter, FFmpeg backend, MP4 container); the first
                         # that opens is used, and a message says so when it is not the first one
out_dir: results/videos  # where FILE.mp4 goes without --out: <out_dir>/<scenario name>.mp4
jobs: 0                  # worker threads painting frames, each with its own OSMesa context; 0 = all cores
camera:                  # the same camera, hence the same scale, in every tile; it looks along +y, level, so the
                         # cart-pole's plane is parallel to the image plane and angles on screen are true angles
  follow: false          # false: fixed, framing the whole rail; true: each tile's camera tracks its cart
  distance_m: 0          # distance from the cart-pole's plane [m]; 0 = fit the rail (fixed) or the pole (follow)
  height_m: 0.25         # height of the point looked at [m]
  margin_m: 0.15         # free space beside each rail end (fixed) or around the pole (follow) [m]
scene:
  shadows: false         # shadow maps cost about 4x the frame time on OSMesa's software rasteriser
  reflection: false      # a reflective floor renders the scene twice
  multisample: 0         # off-screen multisampling (MuJoCo offsamples); 4 samples cost about 40 % more here
overlay:
  impulse_arrow_s: 0.2   # an ideal impulse acts for one physics step; its arrow stays this long [s]
  chart_height_px: 160   # strip chart of theta(t) for all controllers under the tiles, even; 0 = none
preview:                 # --gif FILE.gif: an animated preview made from the same frames
  fps: 10
  width_px: 480
