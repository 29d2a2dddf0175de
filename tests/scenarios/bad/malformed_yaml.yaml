# Bad scenario: broken YAML (an unclosed flow list).
# expect: line 5, column 1: malformed YAML (expected the node content, but found '<stream end>'); fix the YAML syntax
factory: {name: x, max_makespan: 3}
teams: [
