# The default plan on the GPU where one is usable (`auto`: the cuda backend when a device can be
# used, else the cpu backend with a warning). `backend: cuda` insists on the GPU instead.
#   reconplan plan -c configs/gpu.yaml
base: default.yaml
output_dir: out/gpu

backend: auto
