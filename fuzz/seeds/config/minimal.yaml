map: maps/corridor_test.yaml
waypoints: maps/corridor_test_mission.txt
