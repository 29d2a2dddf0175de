% = SHOW ======================================================================================
% in:  mv/4, chg/3, proc/4, charge/3, leave/2
% out: the plan's actions

#show.
#show mv/4.
#show chg/3.
#show proc/4.
#show charge/3.
#show leave/2.
