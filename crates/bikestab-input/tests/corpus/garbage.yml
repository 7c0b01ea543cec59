garbage: [
