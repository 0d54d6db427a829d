# owned by the runtime work; replaced when it lands
