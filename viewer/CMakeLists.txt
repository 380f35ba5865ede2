# The GLFW viewer arrives with its own issue; this stub keeps the layer in the build.
