# More replicas when the pods' CPU (requests) runs hot; clients pick new pods up when they
# re-resolve DNS (on reconnects, and at most every 30 s by default in gRPC).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: frogger
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: frogger
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
