# frogger-server replicas. Every replica computes the same content-addressed model ids, so any
# pod can serve any call; a pod that has not cached a model answers NOT_FOUND and the client
# registers it again. Probes use Kubernetes' native gRPC probe (grpc.health.v1, k8s >= 1.24):
# readiness asks for the service frogger.v1.GraspService, which is NOT_SERVING while the work
# queue is saturated (new work goes to other pods, nothing restarts) and from SIGTERM on;
# liveness asks for "" (the process as a whole).
#
# The bearer token comes from the Secret frogger-auth (key "token"); create it before applying:
#   kubectl create secret generic frogger-auth --from-literal=token="$(openssl rand -hex 32)"
# (README.md: TLS, and how clients send the token.)
apiVersion: apps/v1
kind: Deployment
metadata:
  name: frogger
  labels:
    app.kubernetes.io/name: frogger
spec:
  replicas: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: frogger
  template:
    metadata:
      labels:
        app.kubernetes.io/name: frogger
    spec:
      # The server never talks to the Kubernetes API: no service-account token in the pod.
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      # SIGTERM: health NOT_SERVING and serving on for --drain-seconds (5 s, while the endpoints
      # controller takes the pod out), then in-flight calls get --drain-timeout (20 s): 25 s,
      # inside the grace period. A second signal (the kubelet's SIGKILL aside) exits at once.
      terminationGracePeriodSeconds: 30
      containers:
        - name: frogger-server
          image: frogger-server:latest
          imagePullPolicy: IfNotPresent
          args:
            - --address=0.0.0.0:50051
            - --metrics-address=0.0.0.0:9464
            - --threads=4
            - --cache-mb=2048
            - --drain-seconds=5
            - --drain-timeout=20
          env:
            - name: FROGGER_AUTH_TOKEN
              valueFrom:
                secretKeyRef:
                  name: frogger-auth
                  key: token
          ports:
            - name: grpc
              containerPort: 50051
            - name: metrics
              containerPort: 9464
          readinessProbe:
            grpc:
              port: 50051
              service: frogger.v1.GraspService
            initialDelaySeconds: 2
            periodSeconds: 5
          livenessProbe:
            grpc:
              port: 50051
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            # CPU is what refinement needs; threads = the CPU limit keeps workers busy.
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "4"
              memory: 3Gi
          securityContext:
            runAsNonRoot: true
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
