inputs: {de: rad}
outputs: {de: rad}
