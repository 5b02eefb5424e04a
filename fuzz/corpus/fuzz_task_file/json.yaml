{"objects": [{"name": "a", "size": [20, 20, 20], "at": {"xyz": [170, 0, 0]}}], "tasks": [{"pick": "a", "place": {"xyz": [0, 170, 0]}}]}
