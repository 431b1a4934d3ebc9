#!/usr/bin/env python3
# Fundamental (1/T) amplitude of the horizontal velocity at the kinematics gauges against linear
# theory u = (H/2) w cosh(k s)/sinh(k h) for the incident height H at x = 5 m (three-gauge
# least-squares separation, Mansard & Funke 1980), s = height above the bed. Standard library
# only. Run from this folder: python3 fundamental_velocity.py bare veg
import csv, math, sys
T=1.6; h=0.4; g=9.81; w=2*math.pi/T
k=w*w/g
for _ in range(200): k=w*w/(g*math.tanh(k*h))
def load(p):
    r=list(csv.reader(open(p)))
    hd=r[0]; rows=[[float(v) for v in x] for x in r[1:] if x]
    return hd, rows
def amp(t, x, t0, t1):
    idx=[i for i in range(len(t)) if t0<=t[i]<=t1]
    n=int(math.floor((t[idx[-1]]-t[idx[0]])/T)*T/0.02)
    idx=idx[:n]
    m=sum(x[i] for i in idx)/n
    c=sum((x[i]-m)*math.cos(w*t[i]) for i in idx); s=sum((x[i]-m)*math.sin(w*t[i]) for i in idx)
    return 2*math.hypot(c,s)/n
for run in sys.argv[1:]:
    hd, rows = load(f'{run}/gauges.csv')
    t=[r[0] for r in rows]
    col=lambda n: [r[hd.index(n)] for r in rows]
    t0,t1=12.0, t[-1]
    H=2*amp(t,col('p2'),t0,t1)
    # incident at p2 via 3-gauge LS
    xs=[4.65,5.0,5.35]; names=['p2m','p2','p2p']
    B=[]
    for nm in names:
        x=col(nm); idx=[i for i in range(len(t)) if t0<=t[i]<=t1]
        n=int(math.floor((t[idx[-1]]-t[idx[0]])/T)*T/0.02); idx=idx[:n]
        m=sum(x[i] for i in idx)/n
        B.append(sum(complex(x[i]-m,0)*complex(math.cos(-w*t[i]),math.sin(-w*t[i])) for i in idx)*2/n)
    import cmath
    s=sum(cmath.exp(2j*k*(xx-xs[0])) for xx in xs)
    u1=sum(cmath.exp(1j*k*(xx-xs[0]))*b for xx,b in zip(xs,B)); u2=sum(cmath.exp(-1j*k*(xx-xs[0]))*b for xx,b in zip(xs,B))
    det=9-abs(s)**2; zi=(3*u1-s*u2)/det; zr=(3*u2-s.conjugate()*u1)/det
    Hi=2*abs(zi)
    print(run, f"t {t0}-{t1:.1f}  local H(p2) {H:.4f}  incident {Hi:.4f}  Kr {abs(zr)/abs(zi):.3f}")
    for nm in hd:
        if nm.endswith('_u'):
            sabove=int(nm[1:3])/100
            ua=amp(t,col(nm),t0,t1)
            ul=Hi/2*w*math.cosh(k*sabove)/math.sinh(k*h)
            print(f"  s={sabove:.2f} u1 {ua:.4f}  linear(H_inc) {ul:.4f}  ratio {ua/ul:.3f}")
